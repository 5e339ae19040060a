#!/usr/bin/env bash
# The same small studies under `mpirun -np 2` and locally: every output but the
# wall-clock column must be identical (issue: "CI runs a small study under mpirun -np 2
# and checks it equals the local one"). Usage: mpi_equals_local.sh SEDONSET MPIRUN WORKDIR
set -euo pipefail
bin=$1 mpirun=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cat >"$work/tiny.toml" <<'TOML'
[system]
dim = 2
n = 24
fill_height = 3.0
[contact]
restitution = 0.5
[fluid]
theta = 0.1
re_star = 10.0
drag = "linear"
[run]
t_max = 40.0
[onset]
dwell = 2.0
hold_max = 15.0
theta_max = 0.8
[study]
members = 3
tol = 0.3
theta_lo = 0.06
theta_hi = 0.3
TOML
args=(threshold "$work/tiny.toml" --re-star 3,10 --quiet --no-plot)
"$bin" "${args[@]}" --jobs 2 --out "$work/local" >/dev/null
# Root in CI containers; no shared-memory single-copy there; two slots on any machine.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
"$mpirun" -np 2 --oversubscribe "$bin" "${args[@]}" --jobs 1 --out "$work/mpi" >"$work/mpi.out"
strip() { cut -d, -f1-9,11- "$1"; }  # runs.csv without wall_seconds (column 10)
status=0
for f in threshold.csv levels.csv shields_fits.csv study.json config.toml; do
  cmp -s "$work/local/$f" "$work/mpi/$f" || { echo "differs: $f"; diff "$work/local/$f" "$work/mpi/$f" | head; status=1; }
done
diff <(strip "$work/local/runs.csv") <(strip "$work/mpi/runs.csv") >/dev/null || { echo "differs: runs.csv"; status=1; }
[ -s "$work/mpi/threshold.csv" ] || { echo "no threshold.csv from the MPI run"; status=1; }
# study.early_verdict under MPI: members still queued on rank 0 are taken back, those
# already handed to a rank finish and are left out; the study equals the local one.
eargs=(threshold "$work/tiny.toml" --re-star 10 --members 5 --set study.early_verdict=true --quiet --no-plot)
"$bin" "${eargs[@]}" --jobs 2 --out "$work/elocal" >/dev/null
"$mpirun" -np 2 --oversubscribe "$bin" "${eargs[@]}" --jobs 1 --out "$work/empi" >"$work/empi.out"
for f in threshold.csv levels.csv study.json; do
  cmp -s "$work/elocal/$f" "$work/empi/$f" || { echo "differs (early verdict): $f"; diff "$work/elocal/$f" "$work/empi/$f" | head; status=1; }
done
diff <(strip "$work/elocal/runs.csv") <(strip "$work/empi/runs.csv") >/dev/null ||
  { echo "differs (early verdict): runs.csv"; status=1; }
# Two studies in a row on one executor (a threshold search, then onset ramps from beds
# prepared below its Θc): the hysteresis study.
hargs=(hysteresis "$work/tiny.toml" --re-star 10 --restitution 0.5 --onset-members 3 --quiet --no-plot)
"$bin" "${hargs[@]}" --jobs 2 --out "$work/hlocal" >/dev/null
"$mpirun" -np 2 --oversubscribe "$bin" "${hargs[@]}" --jobs 1 --out "$work/hmpi" >"$work/hmpi.out"
for f in hysteresis.csv cessation/threshold.csv onset/weibull.csv; do
  cmp -s "$work/hlocal/$f" "$work/hmpi/$f" || { echo "differs: $f"; diff "$work/hlocal/$f" "$work/hmpi/$f" | head; status=1; }
done
ostrip() { cut -d, -f1-12,14- "$1"; }  # onset.csv without wall_seconds (column 13)
diff <(ostrip "$work/hlocal/onset/onset.csv") <(ostrip "$work/hmpi/onset/onset.csv") >/dev/null ||
  { echo "differs: onset/onset.csv"; status=1; }
[ -s "$work/hmpi/hysteresis.csv" ] || { echo "no hysteresis.csv from the MPI run"; status=1; }
# An error on rank 0 interrupts the other ranks' runs at once. The search submits both
# levels together: Θ = 1 goes to rank 1 (other ranks first) and runs 20 000 t0 (minutes),
# Θ = 3 to rank 0, where it cannot run (dt against τ_ν). The study must stop within
# seconds, with rank 1's run interrupted, not finished.
start=$SECONDS
set +e
"$mpirun" -np 2 --oversubscribe "$bin" threshold "$work/tiny.toml" --re-star 0.01 --set study.theta_lo=1 \
  --set study.theta_hi=3 --set run.steps_per_collision=100 --set run.t_max=20000 --members 1 --jobs 1 \
  --out "$work/abort" --quiet --no-plot >"$work/abort.out" 2>&1
code=$?
set -e
took=$((SECONDS - start))
[ $code -ne 0 ] || { echo "abort: the study should have failed"; status=1; }
grep -q "could not run" "$work/abort.out" || { echo "abort: no error message"; status=1; }
[ $took -lt 60 ] || { echo "abort: took $took s: rank 1 finished its run instead of stopping"; status=1; }
grep -q '"status": "interrupted"' "$work/abort/runs/re_0.01/theta_1/m00/summary.json" ||
  { echo "abort: rank 1's run was not interrupted"; status=1; }
[ $status -eq 0 ] && echo "MPI studies equal the local ones ($(($(wc -l <"$work/mpi/runs.csv") - 1)) threshold runs, $(($(wc -l <"$work/hmpi/onset/onset.csv") - 1)) onset ramps); an error on rank 0 stopped rank 1's run in $took s"
exit $status
