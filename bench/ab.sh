#!/bin/bash
# Alternated A/B timing of two sedonset binaries on the same beds (issue #14's rule: a
# speed change lands with alternated runs, since single runs on a shared VM vary up to 2×).
#
#   bench/ab.sh OLD_BINARY NEW_BINARY [PAIRS]
#
# For each row below, PAIRS times (default 2): `OLD bench ROW`, then `NEW bench ROW`;
# prints the median particle-steps/s of each. ROWS overrides the rows: a list of
# "name|bench arguments" entries separated by newlines. Stop background studies first
# (kill -STOP), or compare only figures taken under the same load.
set -euo pipefail
old=${1:?usage: bench/ab.sh OLD_BINARY NEW_BINARY [PAIRS]}
new=${2:?usage: bench/ab.sh OLD_BINARY NEW_BINARY [PAIRS]}
pairs=${3:-2}
off="--set fluid.flow=still --set fluid.drag=linear --set fluid.theta=0.1 --set fluid.re_star=10"
ROWS=${ROWS:-"full model N=400|S-1-quick --set system.n=400
full model N=4000|S-1-quick --set system.n=4000
fluid off N=400|S-1 --set system.n=400 $off
fluid off N=4000|S-1 --set system.n=4000 $off"}
here=$(cd "$(dirname "$0")/.." && pwd)
py=$("$here/scripts/find-python.sh" 2>/dev/null || echo python3)
rate() { "$@" | "$py" -c "import json,sys; print('%.4g' % json.load(sys.stdin)['median_particle_steps_per_second'])"; }
printf '%-20s %-5s %-12s %-12s\n' row pair old new
while IFS='|' read -r name args; do
  [ -z "$name" ] && continue
  for ((k = 1; k <= pairs; ++k)); do
    # shellcheck disable=SC2086  # args is a list of words
    a=$(rate "$old" bench $args --settle 30 --seconds 2 --repeats 3)
    # shellcheck disable=SC2086
    b=$(rate "$new" bench $args --settle 30 --seconds 2 --repeats 3)
    printf '%-20s %-5s %-12s %-12s\n' "$name" "$k" "$a" "$b"
  done
done <<< "$ROWS"
