#!/usr/bin/env bash
# The quick maps and map checks of docs/VALIDATION.md §a and §c and the README's Presets
# tables: each MAP is one threshold study, run into OUT/MAP (default runs/validation; a
# rerun reuses every finished run, so an interrupted map resumes), its threshold.csv and
# levels.csv then kept in docs/data/validation/MAP-{threshold,levels}.csv, the record the
# tables are made from. Prints the study's table and its runs' summed wall time.
#
#   bench/validation/validation_maps.sh MAP [OUT]       (MAP = list prints the maps)
#   SEDONSET_BIN=path runs that binary instead of build/sedonset (a copy, for long
#   background runs, so that a rebuild does not change the program under them).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/../.."
map=${1:?usage: bench/validation/validation_maps.sh MAP [OUT] (MAP = list prints the maps)}
out=${2:-runs/validation}
bin=${SEDONSET_BIN:-build/sedonset}
skip="--set fluid.phi_skip=0.01"
high="--re-star 4.5,17,67,260,1000,2000"
# name|arguments of `sedonset threshold`
maps=(
  "S-1-quick-high|S-1-quick $high"
  "S-2-quick-high|S-2-quick $high"
  "S-2-quick-low|S-2-quick --re-star 0.03,0.19,1.2 $skip"
  "S-3-quick|S-3-quick $skip"
  "S-3-quick-en|S-3-quick --vary contact.restitution=0.1,0.9 $skip"
  "S-5-quick|S-5-quick $skip"
  # The φ skip checked on the maps' physics: one Re* of each skipped map without it.
  "S-3-quick-noskip-0.29|S-3-quick --re-star 0.29"
  "S-5-quick-noskip-1.4|S-5-quick --re-star 1.4"
  # Is the skip's one-step shift a bias? The two shifted rows with ten members per level.
  "skip-bias-S-1-190|S-1-quick --re-star 190 --members 10 --vary fluid.phi_skip=0,0.01"
  "skip-bias-S-3-0.29|S-3-quick --re-star 0.29 --members 10 --vary fluid.phi_skip=0,0.01"
  # The grain scope of the skip (fluid.phi_skip_scope) against the rows above.
  "scope-grain-S-1-190|S-1-quick --re-star 190 --members 10 --set fluid.phi_skip=0.01 --set fluid.phi_skip_scope=grain"
)
if [ "$map" = list ]; then
  for m in "${maps[@]}"; do echo "${m%%|*}: sedonset threshold ${m#*|}"; done
  exit 0
fi
args=""
for m in "${maps[@]}"; do [ "${m%%|*}" = "$map" ] && args=${m#*|}; done
if [ -z "$args" ]; then
  echo "bench/validation/validation_maps.sh: unknown map $map (bench/validation/validation_maps.sh list)" >&2
  exit 2
fi
[ -x "$bin" ] || make build >/dev/null
dir="$out/$map"
start=$(date +%s)
# shellcheck disable=SC2086  # args is a list of words
"$bin" threshold $args --out "$dir"
wall=$(($(date +%s) - start))
# shellcheck source=bench/validation/records.sh
. bench/validation/records.sh
for t in threshold levels; do keep_record "$dir/$t.csv" "$map-$t.csv"; done
core=$(core_seconds "$dir/runs.csv")
echo "$map: $(($(wc -l < "$dir/runs.csv") - 1)) runs, ${wall} s wall this call, ${core} core-s in all; kept in $record/$map-{threshold,levels}.csv"
