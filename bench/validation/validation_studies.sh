#!/usr/bin/env bash
# The onset, hysteresis and cessation studies of docs/VALIDATION.md (§d and S-8): each
# STUDY is one `sedonset onset`, `hysteresis` or `threshold` run into OUT/STUDY (default
# runs/validation; a rerun reuses every finished ramp and search, so an interrupted study
# resumes), its CSV files then kept in docs/data/validation/STUDY-*.csv, the record the
# tables are made from. Prints the summed wall time of its runs (core-seconds here).
#
#   bench/validation/validation_studies.sh STUDY [OUT]    (STUDY = list prints the studies)
#   SEDONSET_BIN=path runs that binary instead of build/sedonset (a copy, for long
#   background runs, so that a rebuild does not change the program under them).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/../.."
study=${1:?usage: bench/validation/validation_studies.sh STUDY [OUT] (STUDY = list prints the studies)}
out=${2:-runs/validation}
bin=${SEDONSET_BIN:-build/sedonset}
# name|command|arguments
studies=(
  # S-8 as the study ran it: W series of 2D frictional beds, one series per fill.
  "S-8-quick|onset|S-8-quick"
  "S-8-quick-fill20|onset|S-8-quick --set system.fill_height=20"
  "S-8a-10|onset|S-8-asperity-quick"
  "S-8a-10-067|onset|S-8-asperity-quick --set onset.theta_prep=0.067"
  "S-8a-20|onset|S-8-asperity-quick --set system.fill_height=20"
  "S-8a-40|onset|S-8-asperity-quick --set system.fill_height=40"
  # §d: cessation against the large-bed limit of onset at Re* = 3.
  "d-hysteresis|hysteresis|S-3-quick --re-star 3 --restitution 0.1,0.9 --reference S-1-quick --onset-sizes 5,10,20 --onset-members 12"
  "d-S-1-quick-50|hysteresis|S-1-quick --re-star 3 --restitution 0.9 --onset-sizes 5,10,20 --onset-members 50"
  # The same with W = 40 D added (its 150 shorter ramps are those of d-S-1-quick-50: a copy
  # of that folder makes this one run only the 50 ramps at W = 40 D).
  "d-S-1-quick-50-W40|hysteresis|S-1-quick --re-star 3 --restitution 0.9 --onset-sizes 5,10,20,40 --onset-members 50"
  # And W = 80 D (2676 grains), seeded the same way from a copy of d-S-1-quick-50-W40.
  "d-S-1-quick-50-W80|hysteresis|S-1-quick --re-star 3 --restitution 0.9 --onset-sizes 5,10,20,40,80 --onset-members 50"
  # W = 80 D alone, 16 ramps (what fits one session here): member k has seed run.seed + k
  # at every size, and the cessation search is rerun (deterministic, the same bracket), so
  # these are the first 16 ramps of the line above; the joint fit over 5-80 D merges them
  # with d-S-1-quick-50-W40's (sedonset weibull).
  "d-S-1-quick-16-W80|hysteresis|S-1-quick --re-star 3 --restitution 0.9 --onset-sizes 80 --onset-members 16"
  # The cessation side at larger N (the hysteresis command's search is the quick one, N = 200).
  "d-cessation-N800|threshold|S-1-quick --re-star 3 --set system.n=800"
  "d-cessation-N1600|threshold|S-1-quick --re-star 3 --set system.n=1600"
  "d-cessation-N3200|threshold|S-1-quick --re-star 3 --set system.n=3200"
  # The same with the run cap x4 (both terms), as §a's cap rows.
  "d-cessation-N1600-cap-x4|threshold|S-1-quick --re-star 3 --set system.n=1600 --set run.t_max=600 --set run.t_max_advective=400"
  "d-cessation-N3200-cap-x4|threshold|S-1-quick --re-star 3 --set system.n=3200 --set run.t_max=600 --set run.t_max_advective=400"
  "d-cessation-N200-cap-x4|threshold|S-1-quick --re-star 3 --set run.t_max=600 --set run.t_max_advective=400"
  # Cessation on the onset study's own W = 80 D strip (lx = 80 D; ly and the fill of the
  # N = 200 box; 2675 grains), with the cap x4: the same bed on both sides of the comparison.
  "d-cessation-W80-strip-cap-x4|threshold|S-1-quick --re-star 3 --set system.lx=80 --set system.ly=5.9809729611106475 --set system.n=2675 --set run.t_max=600 --set run.t_max_advective=400"
  # W = 160 D onset ramps (5350 grains), members 0-15 as in d-S-1-quick-16-W80.
  "d-S-1-quick-16-W160|hysteresis|S-1-quick --re-star 3 --restitution 0.9 --onset-sizes 160 --onset-members 16"
)
if [ "$study" = list ]; then
  for s in "${studies[@]}"; do
    rest=${s#*|}
    echo "${s%%|*}: sedonset ${rest%%|*} ${rest#*|}"
  done
  exit 0
fi
cmd="" args=""
for s in "${studies[@]}"; do
  if [ "${s%%|*}" = "$study" ]; then
    rest=${s#*|}
    cmd=${rest%%|*} args=${rest#*|}
  fi
done
if [ -z "$cmd" ]; then
  echo "bench/validation/validation_studies.sh: unknown study $study (bench/validation/validation_studies.sh list)" >&2
  exit 2
fi
[ -x "$bin" ] || make build >/dev/null
dir="$out/$study"
start=$(date +%s)
# shellcheck disable=SC2086  # args is a list of words
"$bin" "$cmd" $args --quiet --out "$dir"
wall=$(($(date +%s) - start))
# shellcheck source=bench/validation/records.sh
. bench/validation/records.sh
keep() { keep_record "$1" "$study-$2"; }
if [ "$cmd" = threshold ]; then
  keep "$dir/threshold.csv" threshold.csv
  keep "$dir/levels.csv" levels.csv
  core=$(core_seconds "$dir/runs.csv")
elif [ "$cmd" = onset ]; then
  keep "$dir/onset.csv" onset.csv
  keep "$dir/weibull.csv" weibull.csv
  core=$(core_seconds "$dir/runs.csv")
else
  keep "$dir/hysteresis.csv" hysteresis.csv
  core=0
  # The main set's searches and ramps, and the --reference set's in reference/.
  for part in "" reference/; do
    [ -d "$dir/${part}cessation" ] || continue
    tag=${part%/}${part:+-}
    keep "$dir/${part}cessation/threshold.csv" "${tag}threshold.csv"
    core=$((core + $(core_seconds "$dir/${part}cessation/runs.csv")))
    if [ -f "$dir/${part}onset/onset.csv" ]; then
      keep "$dir/${part}onset/onset.csv" "${tag}onset.csv"
      if [ -f "$dir/${part}onset/weibull.csv" ]; then keep "$dir/${part}onset/weibull.csv" "${tag}weibull.csv"; fi
      core=$((core + $(core_seconds "$dir/${part}onset/runs.csv")))
    fi
  done
fi
echo "$study: ${wall} s wall this call, ${core} core-s in all; kept in $record/$study-*.csv"
