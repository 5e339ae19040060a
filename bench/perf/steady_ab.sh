#!/bin/bash
# Alternated A/B of two sedonset binaries on `sedonset bench`'s steady rate:
#
#   bench/perf/steady_ab.sh OLD_BINARY NEW_BINARY PAIRS BENCH_ARGS...
#
# Each pair runs `OLD bench BENCH_ARGS`, then `NEW bench BENCH_ARGS`, on core 0, and prints
# the two median particle-steps/s and their ratio (new / old); then the median ratio. For
# a change whose effect `bench/perf/fixed_ab.sh` cannot see (a change to the bench loop itself,
# or a binary that does not keep every bit), and for beds too large for a fixed-work run.
# The VM's speed regimes can move a rate within a pair: read the ratios' range too.
# Example:
#
#   bench/perf/steady_ab.sh old/sedonset build/sedonset 3 S-1 --set system.n=40000 \
#     --set fluid.flow=still --set fluid.drag=linear --set fluid.theta=0.1 \
#     --set fluid.re_star=10 --settle 20 --seconds 3 --repeats 1
set -euo pipefail
usage='usage: bench/perf/steady_ab.sh OLD_BINARY NEW_BINARY PAIRS BENCH_ARGS...'
old=${1:?$usage}
new=${2:?$usage}
pairs=${3:?$usage}
shift 3
here=$(cd "$(dirname "$0")/../.." && pwd)
py=$("$here/scripts/find-python.sh" 2>/dev/null || echo python3)
pin=()
command -v taskset >/dev/null 2>&1 && pin=(taskset -c 0)

# The median rate of `BINARY bench ARGS...`; stops the script if the run fails.
rate_of() {
  local out
  if ! out=$("${pin[@]}" "$1" bench "${@:2}"); then
    echo "error: '$1 bench ${*:2}' failed" >&2
    exit 1
  fi
  "$py" -c "import json, sys; print(json.load(sys.stdin)['median_particle_steps_per_second'])" <<< "$out"
}

# shellcheck source=bench/perf/pairs.sh
. "$here/bench/pairs.sh"
alternate_pairs "$old" "$new" "$pairs" new/old particle-steps/s rate_of "$@"
