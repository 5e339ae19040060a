#!/bin/bash
# The cost of each switch beyond the study (docs/EXTENSIONS.md, MODEL.md §3 and §12) on
# S-1-quick physics: `sedonset bench` of N = 400 with every φ refresh made, in the
# stokes convention (which the wall law needs), one row per switch, alternated ROUNDS
# times (default 3) on core 0. The contact pass is pinned to its vector form (the
# timed choice between scalar and vector swings whole rows by 30 % on this VM), except
# where the switch itself needs the scalar one (restitution by St).
#
#   bench/perf/extension_costs.sh [ROUNDS] [CSV]
#
# CSV (default docs/data/perf/epyc-2vcpu/extension-costs.csv) gets per switch the median
# rate (particle-steps/s) and the step's time against the base row's. Pause background
# studies first. SEDONSET_BIN runs another binary.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${SEDONSET_BIN:-$here/build/sedonset}
rounds=${1:-3}
csv=${2:-$here/docs/data/perf/epyc-2vcpu/extension-costs.csv}
py=$("$here/scripts/find-python.sh")
base="S-1-quick --set system.n=400 --set fluid.phi_skip=0 --set fluid.re_star_convention=stokes"
rows=(
  "the study's model (stokes convention)|"
  "fluid.profile = wall|--set fluid.profile=wall"
  "wall profile, W&S lift|--set fluid.profile=wall --set fluid.lift_model=wiberg-smith"
  "study profile, W&S lift|--set fluid.lift_model=wiberg-smith"
  "contact.restitution_model = stokes|--set contact.restitution_model=stokes"
  "fluid.turbulence = stress|--set fluid.turbulence=stress"
  "fluid.turbulence = field|--set fluid.turbulence=field"
  "all together|--set fluid.profile=wall --set fluid.lift_model=wiberg-smith --set contact.restitution_model=stokes --set fluid.turbulence=field"
)
pin=()
command -v taskset >/dev/null 2>&1 && pin=(taskset -c 0)
raw=$(mktemp)
for ((r = 1; r <= rounds; ++r)); do
  for row in "${rows[@]}"; do
    name=${row%%|*} extra=${row#*|}
    contacts=--vector-contacts
    case "$extra" in *restitution_model=stokes*) contacts= ;; esac
    # shellcheck disable=SC2086
    rate=$("${pin[@]}" "$bin" bench $base $extra $contacts 2>/dev/null |
      "$py" -c "import json,sys; print('%.6g' % json.load(sys.stdin)['median_particle_steps_per_second'])")
    printf '%s\t%s\n' "$name" "$rate" | tee -a "$raw"
  done
done
"$py" - "$raw" "$csv" <<'EOF'
import csv, statistics, sys
rates = {}
for line in open(sys.argv[1]):
    name, rate = line.rstrip("\n").split("\t")
    rates.setdefault(name, []).append(float(rate))
names = list(rates)
base = statistics.median(rates[names[0]])
with open(sys.argv[2] + ".part", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["switch", "rounds", "median_rate", "step_time_vs_base"])
    for n in names:
        m = statistics.median(rates[n])
        w.writerow([n, len(rates[n]), f"{m:.4g}", f"{base / m:.3f}"])
import os
os.replace(sys.argv[2] + ".part", sys.argv[2])
print(open(sys.argv[2]).read(), end="")
EOF
rm -f "$raw"
