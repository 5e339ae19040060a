#!/usr/bin/env bash
# The numbers of docs/VALIDATION.md. Each row is one complete threshold study (S-1
# physics from S-1-quick: N = 200, 5 members, tol 0.1, runs of max(150 t0, 100 D/v0)) at
# the low and the high Re* of the section, with one setting changed. Every study lives in
# OUT/<section>/<row>/re_<Re*>; rerunning reuses every finished run, so an interrupted
# section resumes where it stopped. Prints a Markdown table per section: Θc, bracket,
# runs, and the runs' summed wall time (core-seconds on this machine).
#
#   bench/validation/validation.sh SECTION [OUT]        OUT defaults to runs/validation
#   SECTION: convergence (VALIDATION.md §a) | sensitivity (§b) | noise (seed replicates of
#   the base row) | claims (§b's claims at ten members on two seed sets) | extensions
#   (docs/EXTENSIONS.md: the curve with each effect beyond the study, at the Re* of
#   RE_LIST, default "3 10 30 100 300 1000") | table SECTION (print only)
#   RE_LOW / RE_HIGH (environment) change the two Re* values (default 0.3 and 190);
#   RUN_RE=190 runs the rows at that Re* only (the table still shows both);
#   ONLY='regex' runs only the rows whose name matches (e.g. ONLY='base|N = 400');
#   SEDONSET_BIN=path runs that binary instead of build/sedonset.
# The table is also kept in docs/data/validation/SECTION.csv, the record that
# VALIDATION.md's tables are made from: a row whose study folder is absent (the folders
# live outside the repository and may be gone) keeps its recorded line; a row that ran
# replaces it. RUN_RE and ONLY limit what runs, never what the table shows.
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/../.."
section=${1:?usage: bench/validation/validation.sh convergence|sensitivity|noise|table SECTION [OUT]}
print_only=0
if [ "$section" = table ]; then
  print_only=1
  section=${2:?usage: bench/validation/validation.sh table SECTION [OUT]}
  shift
fi
out=${2:-runs/validation}
re_low=${RE_LOW:-0.3}
re_high=${RE_HIGH:-190}
# SEDONSET_BIN: a copy of the binary for long background runs, so a rebuild of build/
# does not change the program under a running section.
bin=${SEDONSET_BIN:-build/sedonset}
[ -x "$bin" ] || make build >/dev/null

# name|arguments after `threshold S-1-quick` (the base preset)
case "$section" in
  convergence)
    rows=(
      "base|"
      "run length ÷4|--set run.t_max=37.5 --set run.t_max_advective=25"
      "run length ×4|--set run.t_max=600 --set run.t_max_advective=400"
      "N = 400|--set system.n=400"
      "N = 800|--set system.n=800"
      "members 10|--members 10"
      "N = 400, members 10|--set system.n=400 --members 10"
      "dt ÷2 (60 steps per collision)|--set run.steps_per_collision=60"
      "K = 20 000|--set contact.stiffness=20000"
      # Larger beds with φ skipped while no grain has moved 0.01 D (fluid.phi_skip, which
      # leaves N = 800's bracket and the base's unchanged, VALIDATION.md §a): N = 1600
      # costs ≈ 7000 core-s instead of ≈ 12 000, N = 3200 ≈ 15 000. Run with RUN_RE=0.3 here.
      "N = 800, φ skip 0.01|--set system.n=800 --set fluid.phi_skip=0.01"
      "N = 1600, φ skip 0.01|--set system.n=1600 --set fluid.phi_skip=0.01"
      "N = 3200, φ skip 0.01|--set system.n=3200 --set fluid.phi_skip=0.01"
      # Is the fall with N the fixed cap's? Larger beds take longer to stop (VALIDATION.md
      # §a, bench/validation/validation_stopping.py): N = 800 with the cap × 4. Run with RUN_RE=0.3.
      "N = 800, φ skip 0.01, run length ×4|--set system.n=800 --set fluid.phi_skip=0.01 --set run.t_max=600 --set run.t_max_advective=400"
      # The next length, × 16, to see whether N = 800 converges in run length (two
      # successive ×4 steps within the bracket, VALIDATION.md §a). Run with RUN_RE=0.3.
      "N = 800, φ skip 0.01, run length ×16|--set system.n=800 --set fluid.phi_skip=0.01 --set run.t_max=2400 --set run.t_max_advective=1600"
    )
    ;;
  sensitivity)
    rows=(
      "base|"
      "e_n = 0.5|--set contact.restitution=0.5"
      "e_n = 0.1|--set contact.restitution=0.1"
      "s = 1.73|--set fluid.density_ratio=1.73"
      "s = 2.65|--set fluid.density_ratio=2.65"
      "b = 2|--set fluid.b=2"
      "φ_m = 0.62|--set fluid.phi_m=0.62"
      "f_max = 4|--set fluid.f_max=4"
      "f_max = 2|--set fluid.f_max=2"
      "φ: layer|--set fluid.phi=layer"
      "φ: others|--set fluid.phi=others"
      "φ: centres|--set fluid.phi=centres"
      "damping: relative|--set contact.damping=relative"
      "stop thresholds ÷10|--set run.a_thresh=0.01 --set run.v_thresh=1e-4"
      "lattice spacing ×1.3|--set system.lattice_spacing=1.3"
      "lattice 5 D above the floor|--set system.lattice_z0=5"
      "verdict: four in five move|--set study.mobile_fraction=0.8 --fit-levels 3"
    )
    ;;
  noise)
    # The base row again with other seeds: how far a 5-member Θc moves by chance alone,
    # the yardstick for the other sections' differences.
    rows=(
      "base|"
      "seeds 6–10|--seed 6"
      "seeds 11–15|--seed 11"
      "seeds 16–20|--seed 16"
      "seeds 21–25|--seed 21"
    )
    ;;
  claims)
    # Each setting that tests a claim of the study (MODEL.md §11), at ten members and on
    # two seed sets, each against the base row of the same seeds; the base on two more
    # sets measures the noise of a ten-member Θc. bench/validation/validation_claims.py decides.
    settings=(
      "base|"
      "e_n = 0.5|--set contact.restitution=0.5"
      "e_n = 0.1|--set contact.restitution=0.1"
      "b = 2|--set fluid.b=2"
      "φ_m = 0.62|--set fluid.phi_m=0.62"
      "f_max = 4|--set fluid.f_max=4"
      "f_max = 2|--set fluid.f_max=2"
      "φ: layer|--set fluid.phi=layer"
      "stop thresholds ÷10|--set run.a_thresh=0.01 --set run.v_thresh=1e-4"
      "lattice spacing ×1.3|--set system.lattice_spacing=1.3"
      "lattice 5 D above the floor|--set system.lattice_z0=5"
      "K = 20 000|--set contact.stiffness=20000"
    )
    rows=()
    for s in "${settings[@]}"; do
      rows+=("${s%%|*}, seeds 1–10|${s#*|} --members 10")
      rows+=("${s%%|*}, seeds 11–20|${s#*|} --members 10 --seed 11")
    done
    rows+=("base, seeds 21–30|--members 10 --seed 21" "base, seeds 31–40|--members 10 --seed 31")
    ;;
  extensions)
    # docs/EXTENSIONS.md: the Shields curve of S-1-quick physics in the textbook Re* (the
    # stokes convention) with each effect of MODEL.md §12 and §3's restitution by St, at
    # the literature's defaults, and all together; Θ searched from 0.01 so that a curve
    # falling below the study's 0.05 is still bracketed. Re* from RE_LIST.
    base_ext="--set fluid.re_star_convention=stokes --set study.theta_lo=0.01"
    field_half="--set fluid.turbulence=field --set fluid.turbulence_sigma_u=1.15 --set fluid.turbulence_sigma_w=0.635 --set fluid.turbulence_reynolds_stress=0.25"
    # Under a fluctuating drive a bed at rest vibrates above the study's instantaneous
    # |v| threshold (the row "…, instantaneous verdict": below range everywhere), so the
    # turbulence rows stop by each grain's mean speed over 10 D/v0 (run.stop_verdict;
    # EXTENSIONS.md "Stopping under turbulence"), and so does a control row without it.
    window="--set run.stop_verdict=window-mean --set run.stop_window=10"
    rows=(
      "base|$base_ext"
      "wall profile|$base_ext --set fluid.profile=wall"
      "wall profile, W&S lift|$base_ext --set fluid.profile=wall --set fluid.lift_model=wiberg-smith"
      "study profile, W&S lift|$base_ext --set fluid.lift_model=wiberg-smith"
      "restitution by St|$base_ext --set contact.restitution_model=stokes"
      "stress turbulence, I = 0.4, instantaneous verdict|$base_ext --set fluid.turbulence=stress"
      "base, window-mean verdict|$base_ext $window"
      "stress turbulence, I = 0.4|$base_ext $window --set fluid.turbulence=stress"
      "field turbulence|$base_ext $window --set fluid.turbulence=field"
      "all together|$base_ext $window --set fluid.profile=wall --set fluid.lift_model=wiberg-smith --set contact.restitution_model=stokes --set fluid.turbulence=field"
      "stress turbulence, I = 0.2|$base_ext $window --set fluid.turbulence=stress --set fluid.turbulence_intensity=0.2"
      "field turbulence, half intensity|$base_ext $window $field_half"
      # Sensitivity of the turbulence rows to what is not the literature's: the verdict's
      # window, the field's correlation length (2 D, "a few D") and its time.
      "stress turbulence, I = 0.4, window 30 D/v0|$base_ext $window --set fluid.turbulence=stress --set run.stop_window=30"
      "field turbulence, L = 4 D|$base_ext $window --set fluid.turbulence=field --set fluid.turbulence_length=4"
      "field turbulence, time ×3|$base_ext $window --set fluid.turbulence=field --set fluid.turbulence_time=0.406"
      # The curve closest to the Shields curve, on ten members and two other seed sets.
      "wall profile, W&S lift, seeds 21–30|$base_ext --set fluid.profile=wall --set fluid.lift_model=wiberg-smith --members 10 --seed 21"
      "wall profile, W&S lift, seeds 31–40|$base_ext --set fluid.profile=wall --set fluid.lift_model=wiberg-smith --members 10 --seed 31"
    )
    ;;
  *)
    echo "bench/validation/validation.sh: unknown section $section (convergence, sensitivity, noise, claims, extensions)" >&2
    exit 2
    ;;
esac

res=("$re_low" "$re_high")
# shellcheck disable=SC2206
[ "$section" = extensions ] && res=(${RE_LIST:-3 10 30 100 300 1000})
echo "| setting | Re* | Θc | bracket | state | runs | core-s |"
echo "|---|---|---|---|---|---|---|"
header="setting,re_star,theta_c,theta_lo,theta_hi,state,runs,core_seconds"
record="docs/data/validation/$section.csv"
csv="$out/$section.csv"  # the same table as CSV, for bench/validation/validation_plot.py
mkdir -p "$out" "$(dirname "$record")"
echo "$header" > "$csv.part"
# The line of row $name at Re* $re in a CSV file (names are quoted and may hold commas;
# the Re* compared as numbers).
row_of() {
  awk -v prefix="\"$name\"," -v re="$re" 'index($0, prefix) == 1 {
    split(substr($0, length(prefix) + 1), f, ","); if (f[1] + 0 == re + 0) print }' "$1"
}
for row in "${rows[@]}"; do
  name=${row%%|*} extra=${row#*|}
  # ASCII folder names that keep ÷ and × apart (a plain tr would map both to "_").
  slug=$(echo "$name" | sed 's/÷/div/g; s/×/x/g; s/φ/phi/g; s/–/-/g' | tr -c 'a-zA-Z0-9_\n' '_')
  selected=1
  if [ -n "${ONLY:-}" ] && ! echo "$name" | grep -Eq "$ONLY"; then selected=0; fi
  for re in "${res[@]}"; do
    dir="$out/$section/$slug/re_$re"
    if [ "$print_only" = 0 ] && [ "$selected" = 1 ] && { [ -z "${RUN_RE:-}" ] || [ "$RUN_RE" = "$re" ]; }; then
      # shellcheck disable=SC2086
      "$bin" threshold S-1-quick --re-star "$re" --out "$dir" --quiet --no-plot $extra >/dev/null
    fi
    if [ -f "$dir/threshold.csv" ]; then
      core=$(awk -F, 'NR > 1 { s += $10 } END { printf "%.0f", s }' "$dir/runs.csv")
      tail -n +2 "$dir/threshold.csv" | while IFS=, read -r r _ _ tc lo hi state _ _ runs _; do
        printf '"%s",%s,%s,%s,%s,%s,%s,%s\n' "$name" "$r" "$tc" "$lo" "$hi" "$state" "$runs" "$core" >> "$csv.part"
      done
    elif [ -f "$record" ]; then
      # The recorded line of this row at this Re* (the Re* compared as numbers).
      row_of "$record" >> "$csv.part"
    fi
    line=$(row_of "$csv.part" | tail -n 1)
    if [ -z "$line" ]; then
      echo "| $name | $re | (not run) | | | | |"
    else
      echo "${line#*\",}" | awk -F, -v name="$name" '{ printf "| %s | %s | %.4g | [%.4g, %.4g] | %s | %s | %s |\n", name, $1, $2, $3, $4, $5, $6, $7 }'
    fi
  done
done
mv "$csv.part" "$csv"
cp "$csv" "$record.part" && mv "$record.part" "$record"
