#!/usr/bin/env bash
# A cluster's time limit: SIGTERM to a running `sedonset run` writes a checkpoint and
# exits 130; the same command with --resume finishes the run, and its files equal those
# of the run that was never stopped (wall time apart). The signal comes at whatever step
# the run is at, which is the point: a restart is exact from any check.
# Usage: sigterm_resume.sh SEDONSET WORKDIR
set -euo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work"
args=(S-1-quick --set run.t_max=100 --set run.t_max_advective=0 --set output.trajectory_interval=20 --quiet)
"$bin" run "${args[@]}" --out straight
"$bin" run "${args[@]}" --out split &
pid=$!
sleep 1.5
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
if [ "$rc" = 0 ]; then
  echo "the run ended before the signal: make it longer" >&2
  exit 1
fi
[ "$rc" = 130 ] || { echo "SIGTERM: exit $rc, expected 130" >&2; exit 1; }
[ -f split/checkpoint.ckpt ] || { echo "SIGTERM left no checkpoint" >&2; exit 1; }
"$bin" run "${args[@]}" --out split --resume
[ ! -e split/checkpoint.ckpt ] || { echo "a finished run kept its checkpoint" >&2; exit 1; }
for f in config.toml timeseries.csv profiles.csv final.xyz trajectory.xyz; do
  cmp "straight/$f" "split/$f"
done
strip() { grep -v -e '"wall_seconds"' -e '"particle_steps_per_second"' "$1"; }
diff <(strip straight/summary.json) <(strip split/summary.json)
# A damaged checkpoint is a clear error with exit 2 under --resume, and nothing is lost.
"$bin" run "${args[@]}" --set run.t_max=40 --out damaged --stop-at 20 || [ $? = 130 ]
printf '\x00' | dd of=damaged/checkpoint.ckpt bs=1 seek=100 conv=notrunc status=none
rc=0
"$bin" run "${args[@]}" --set run.t_max=40 --out damaged --resume 2> err.txt || rc=$?
[ "$rc" = 2 ] || { echo "damaged checkpoint: exit $rc, expected 2" >&2; exit 1; }
grep -q "damaged" err.txt || { echo "no 'damaged' in: $(cat err.txt)" >&2; exit 1; }
[ -f damaged/checkpoint.ckpt ] && [ -f damaged/timeseries.csv ]
echo "SIGTERM and --resume: identical files"
