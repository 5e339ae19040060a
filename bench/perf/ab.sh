#!/bin/bash
# Alternated A/B timing of two sedonset binaries on the beds of bench/perf/compare_lammps.sh
# (a speed change lands with alternated runs: single runs on a shared VM vary up to 2×).
#
#   bench/perf/ab.sh OLD_BINARY NEW_BINARY [PAIRS] [CSV]
#
# For each row, PAIRS times (default 3): `OLD bench ROW`, then `NEW bench ROW`, on core 0;
# prints each pair's rates (particle-steps/s) and their ratio new/old, then the row's
# median ratio and range. CSV (optional) gets one line per row: row, pairs, old and new
# median rates, median ratio, lowest and highest ratio. ROWS overrides the rows: a list
# of "name|bench arguments" entries separated by newlines. Pause background studies
# first (kill -STOP), or compare only figures taken under the same load.
set -euo pipefail
old=${1:?usage: bench/perf/ab.sh OLD_BINARY NEW_BINARY [PAIRS] [CSV]}
new=${2:?usage: bench/perf/ab.sh OLD_BINARY NEW_BINARY [PAIRS] [CSV]}
pairs=${3:-3}
csv=${4:-}
# compare_lammps.sh's beds: fluid off (still fluid, linear drag), its full model (S-1-quick
# physics, every φ refresh made) and Cundall–Strack with μ = 0.5.
off="--set fluid.flow=still --set fluid.drag=linear --set fluid.theta=0.1 --set fluid.re_star=10"
d2="--set system.dim=2 --set system.size_ratio=1.4 --set system.fill_height=10"
cs="--set contact.friction=cundall-strack --set contact.mu=0.5"
ROWS=${ROWS:-"fluid off 3D N=400|S-1 --set system.n=400 $off
fluid off 3D N=4000|S-1 --set system.n=4000 $off
fluid off 2D N=200|S-1 $d2 --set system.n=200 $off
fluid off 2D N=2000|S-1 $d2 --set system.n=2000 $off
full model 3D N=400|S-1-quick --set system.n=400 --set fluid.phi_skip=0
full model 3D N=4000|S-1-quick --set system.n=4000 --set fluid.phi_skip=0
full model 2D N=200|S-1-quick $d2 --set system.n=200 --set fluid.phi_skip=0
Cundall-Strack 3D N=400|S-1 --set system.n=400 $off $cs
Cundall-Strack 3D N=4000|S-1 --set system.n=4000 $off $cs
Cundall-Strack 2D N=200|S-1 $d2 --set system.n=200 $off $cs"}
SETTLE=${SETTLE:-20}
here=$(cd "$(dirname "$0")/../.." && pwd)
py=$("$here/scripts/find-python.sh" 2>/dev/null || echo python3)
pin=()
command -v taskset >/dev/null 2>&1 && pin=(taskset -c 0)
rate() {
  "${pin[@]}" "$@" | "$py" -c "import json,sys; print('%.6g' % json.load(sys.stdin)['median_particle_steps_per_second'])"
}
[ -n "$csv" ] && echo "row,pairs,old_rate,new_rate,ratio,ratio_min,ratio_max" > "$csv.part"
printf '%-26s %-5s %-12s %-12s %s\n' row pair old new new/old
while IFS='|' read -r name args; do
  [ -z "$name" ] && continue
  olds=() news=() ratios=()
  for ((k = 1; k <= pairs; ++k)); do
    # shellcheck disable=SC2086  # args is a list of words
    a=$(rate "$old" bench $args --settle "$SETTLE" --seconds 2 --repeats 3)
    # shellcheck disable=SC2086
    b=$(rate "$new" bench $args --settle "$SETTLE" --seconds 2 --repeats 3)
    r=$(awk -v a="$a" -v b="$b" 'BEGIN {printf "%.3f", b / a}')
    olds+=("$a") news+=("$b") ratios+=("$r")
    printf '%-26s %-5s %-12s %-12s %s\n' "$name" "$k" "$a" "$b" "$r"
  done
  line=$("$py" -c "import statistics as s, sys
n = int(sys.argv[1]); v = [float(x) for x in sys.argv[2:]]
o, w, r = v[:n], v[n:2 * n], v[2 * n:]
print('%.6g,%.6g,%.3f,%.3f,%.3f' % (s.median(o), s.median(w), s.median(r), min(r), max(r)))" \
    "$pairs" "${olds[@]}" "${news[@]}" "${ratios[@]}")
  IFS=, read -r _ _ med lo hi <<< "$line"
  printf '%-26s median new/old %s (%s–%s)\n' "$name" "$med" "$lo" "$hi"
  [ -n "$csv" ] && echo "\"$name\",$pairs,$line" >> "$csv.part"
done <<< "$ROWS"
[ -n "$csv" ] && mv "$csv.part" "$csv"
exit 0
