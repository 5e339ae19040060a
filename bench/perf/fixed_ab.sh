#!/bin/bash
# Alternated A/B timing of two sedonset binaries on a fixed amount of work:
#
#   bench/perf/fixed_ab.sh OLD_BINARY NEW_BINARY PAIRS RUN_ARGS...
#
# Each pair runs `OLD run RUN_ARGS` and then `NEW run RUN_ARGS` on core 0 and times each
# as user + system CPU seconds; it prints each pair's speed-up (old time / new time) and
# their median. Both binaries must give the same trajectory (a change that keeps every
# bit), so both do the same work: the bed, its settling and the run to run.t_max (or to
# the run's stop). A run of a few seconds is shorter than this VM's speed regimes last,
# so the ratio within a pair holds where `bench/perf/ab.sh`'s rates swing (PERFORMANCE.md,
# section of 2026-12-19, night). Example:
#
#   bench/perf/fixed_ab.sh old/sedonset build/sedonset 6 S-1 --set system.n=4000 \
#     --set fluid.flow=still --set fluid.drag=linear --set fluid.theta=0.1 \
#     --set fluid.re_star=10 --set run.t_max=20
set -euo pipefail
old=${1:?usage: bench/perf/fixed_ab.sh OLD_BINARY NEW_BINARY PAIRS RUN_ARGS...}
new=${2:?usage: bench/perf/fixed_ab.sh OLD_BINARY NEW_BINARY PAIRS RUN_ARGS...}
pairs=${3:?usage: bench/perf/fixed_ab.sh OLD_BINARY NEW_BINARY PAIRS RUN_ARGS...}
shift 3
here=$(cd "$(dirname "$0")/../.." && pwd)
py=$("$here/scripts/find-python.sh" 2>/dev/null || echo python3)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pin=()
command -v taskset >/dev/null 2>&1 && pin=(taskset -c 0)

# CPU seconds (user + system) of one run; stops the script if the run fails.
seconds() {
  local t
  t=$({
    TIMEFORMAT='%U %S'
    time { "${pin[@]}" "$1" run "${@:2}" --out "$work/run" >/dev/null 2>"$work/err" || touch "$work/failed"; }
  } 2>&1)
  rm -rf "$work/run"
  if [ -e "$work/failed" ]; then
    echo "error: '$1 run ${*:2}' failed:" >&2
    tail -3 "$work/err" >&2
    exit 1
  fi
  awk '{print $1 + $2}' <<< "$t"
}

# shellcheck source=bench/perf/pairs.sh
. "$here/bench/pairs.sh"
alternate_pairs "$old" "$new" "$pairs" old/new s seconds "$@"
