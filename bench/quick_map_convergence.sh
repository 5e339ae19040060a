#!/usr/bin/env bash
# How far Θc of the quick map (S-1-quick: N = 200, t_max = 150 t0, 5 members, tol 0.1)
# moves when t_max, N or the number of members grows, at one or more Re*. Prints one
# Markdown table (the README's "What the quick map is worth"). Each row is a complete
# threshold study into OUT/<row>; rerunning reuses finished runs.
#   bench/quick_map_convergence.sh [RE_STAR_LIST] [OUT]      default: 7.1  runs/quick-map-convergence
set -euo pipefail
cd "$(dirname "$0")/.."
re=${1:-7.1}
out=${2:-runs/quick-map-convergence}
bin=build/sedonset
[ -x "$bin" ] || make build >/dev/null
rows=(
  "quick|"
  "t_max×4|--set run.t_max=600"
  "N×2|--set system.n=400"
  "members×2|--members 10"
)
echo "| variant | Re* | Θc | bracket | runs |"
echo "|---|---|---|---|---|"
for row in "${rows[@]}"; do
  name=${row%%|*} extra=${row#*|}
  dir="$out/$(echo "$name" | tr -c 'a-zA-Z0-9_\n' '_')"
  # shellcheck disable=SC2086
  "$bin" threshold S-1-quick --re-star "$re" --out "$dir" --quiet --no-plot $extra >/dev/null
  tail -n +2 "$dir/threshold.csv" | while IFS=, read -r r _ _ tc lo hi _ _ _ runs _; do
    printf "| %s | %s | %.4f | [%.4f, %.4f] | %s |\n" "$name" "$r" "$tc" "$lo" "$hi" "$runs"
  done
done
