#!/usr/bin/env bash
# Side-by-side throughput of sedonset and LAMMPS (Debian package `lammps`) on the same
# settled bed: frictionless Hookean normal contacts of the same stiffness, damping and
# time step, gravity, a rigid floor, a linear drag toward zero velocity (LAMMPS
# `fix viscous`, sedonset `fluid.flow = "still"` with linear drag), the same neighbor
# skin, box and N. Each code settles its bed from a loose start, then runs a timed
# stretch of at least SECONDS_EACH; the table gives medians over REPEATS in
# particle-steps/s.
#
# The two codes take turns: each repeat runs sedonset (fluid off), LAMMPS and sedonset
# (full model) one after the other, each in a process of its own that settles the same
# bed again, and each ratio is the median of the repeats' own ratios. This VM's speed
# swings by up to 30 % for minutes at a time (docs/PERFORMANCE.md); a repeat lasts well
# under a minute, so its three figures share one regime, where figures taken one code
# after the other (this script until 2026-12-20) did not.
#
#   bench/perf/compare_lammps.sh                  # 3D N = 400, 4000, 40000; 2D N = 200, 2000
#   CSV=docs/data/perf/MACHINE/compare_lammps.csv bench/perf/compare_lammps.sh   # the table as CSV too
#   ROWS="3:400 2:200" bench/perf/compare_lammps.sh
#   ROWS="3:400:cs 3:4000:cs 2:200:cs" bench/perf/compare_lammps.sh   # Cundall–Strack friction
#
# A row DIM:N:cs adds Cundall–Strack friction, μ = 0.5, to both codes: sedonset
# `contact.friction = "cundall-strack"` (k_t = K/(3 D_ij), no tangential damping) and
# LAMMPS `gran/hooke/history` with Kt = K/3 (the same k_t for mean grains; LAMMPS's Kt
# does not depend on the pair's size), gamma_t = 0, xmu = 0.5, dampflag 0.
#
# 3D beds: size ratio 1.2, 5 D deep; 2D beds (disks in the x-z plane; LAMMPS x-y with
# `fix enforce2d`, disc masses): size ratio 1.4, 10 D deep.
#
# Each row also gives sedonset's full model on the same bed (S-1-quick conditions: fluid
# on, local φ, quadratic drag) against the same LAMMPS fluid-off figure. It runs with
# fluid.phi_skip = 0 (every scheduled φ refresh made; the default skips them in a bed
# at rest since 2026-12-22), so that the figure is the per-step model's whatever the bed
# settled to, and compares with the rows of earlier runs.
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/../.."
ROWS=${ROWS:-"3:400 3:4000 3:40000 2:200 2:2000"}
SECONDS_EACH=${SECONDS_EACH:-5}
REPEATS=${REPEATS:-3}
SETTLE=${SETTLE:-20}  # t0

if ! command -v lmp >/dev/null 2>&1; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq lammps >/dev/null
fi
make -s build >/dev/null
SED=build/sedonset
pin=()
command -v taskset >/dev/null 2>&1 && pin=(taskset -c 0)  # every stretch on the same core
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

value() { { grep -E "^$1 = " "$2" || true; } | head -1 | sed -E 's/^[^=]+= ([^ ]+).*/\1/'; }
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
rate() { sed -E 's/.*"median_particle_steps_per_second":([0-9.e+]+).*/\1/'; }  # of `sedonset bench`

printf "%-26s %7s %13s %13s %7s %13s %7s  %s\n" "scene" "N" "sedonset" "LAMMPS" "ratio" "full model" "ratio" \
  "each repeat's ratio, fluid off / full model"
# CSV: one line per row, with the run's date, commit and CPU, for bench/perf/render_performance.py.
csv=${CSV:-}
if [ -n "$csv" ]; then
  mkdir -p "$(dirname "$csv")"
  cpu=$(lscpu 2>/dev/null | sed -nE 's/^Model name: +//p' | head -1 | tr ',' ' ')
  commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
  lmp_version=$(lmp -h 2>/dev/null | sed -nE 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - (.*)$/\1/p' | head -1 | tr ',' ' ')
  echo "date,commit,cpu,lammps,dim,n,friction,repeats,sedonset_rate,lammps_rate,ratio,full_model_rate,full_model_ratio,repeat_ratios" > "$csv.part"
fi
for row in $ROWS; do
  dim=3; n=$row; friction=""
  case $row in *:cs) friction=cs; row=${row%:cs} ;; esac
  case $row in *:*) dim=${row%%:*}; n=${row#*:} ;; esac
  if [ "$dim" = 3 ]; then
    shape=(--set system.dim=3)
  else
    shape=(--set system.dim=2 --set system.size_ratio=1.4 --set system.fill_height=10)
  fi
  if [ -n "$friction" ]; then
    shape+=(--set contact.friction=cundall-strack --set contact.mu=0.5)
  fi
  sets=("${shape[@]}" --set system.n="$n" --set fluid.flow=still --set fluid.drag=linear --set fluid.theta=0.1
        --set fluid.re_star=10)
  $SED config S-1 "${sets[@]}" > "$work/cfg.toml"
  lx=$(value lx "$work/cfg.toml")
  ly=$(value ly "$work/cfg.toml"); [ -n "$ly" ] || ly=1
  dt=$(value dt "$work/cfg.toml"); gamma=$(value gamma "$work/cfg.toml")
  K=$(value stiffness "$work/cfg.toml"); B1=$(value B1 "$work/cfg.toml")
  ds=$(value d_small "$work/cfg.toml"); dl=$(value d_large "$work/cfg.toml")
  skin=$(value skin "$work/cfg.toml")

  # LAMMPS: mass = (D_i/D)^d needs density 6/π (spheres) or 4/π (discs); kn δ equals
  # K(1 − r/D_ij) for mean grains. 2D runs in LAMMPS's x-y plane, gravity along −y.
  settle_steps=$(awk -v t="$SETTLE" -v dt="$dt" 'BEGIN {printf "%d", t / dt}')
  timed_steps=$(awk -v n="$n" -v s="$SECONDS_EACH" 'BEGIN {x = s * 1.2e7 / n; printf "%d", x < 1000 ? 1000 : x}')
  area=$(awk -v a="$lx" -v b="$ly" 'BEGIN {print a * b}')
  top=$(awk -v n="$n" -v A="$area" 'BEGIN {print 4 * n / A + 10}')
  fill=$(awk -v n="$n" -v A="$area" 'BEGIN {print 3 * n / A + 3}')
  if [ "$dim" = 3 ]; then
    geometry="dimension 3
boundary p p fm
region box block 0 $lx 0 $ly 0 $top units box
create_box 2 box
lattice sc $(awk -v d="$dl" 'BEGIN {print 1 / (1.01 * d) ^ 3}')
region fill block 0 $lx 0 $ly 0.6 $fill units box"
    mass="set group all density 1.9098593171"
    motion="fix 1 all nve/sphere
fix 2 all gravity 1.0 vector 0 0 -1
fix 3 all wall/gran hooke $K 0.0 $gamma 0.0 0.0 0 zplane 0.0 NULL"
  else
    geometry="dimension 2
boundary p fm p
region box block 0 $lx 0 $top -0.5 0.5 units box
create_box 2 box
lattice sq $(awk -v d="$dl" 'BEGIN {print 1 / (1.01 * d) ^ 2}')
region fill block 0 $lx 0.6 $fill -0.5 0.5 units box"
    mass="set group all density/disc 1.2732395447"
    motion="fix 1 all nve/sphere disc
fix 2 all gravity 1.0 vector 0 -1 0
fix 3 all wall/gran hooke $K 0.0 $gamma 0.0 0.0 0 yplane 0.0 NULL
fix 5 all enforce2d"
  fi
  pair="pair_style gran/hooke $K 0.0 $gamma 0.0 0.0 0"
  scene="${dim}D bed, fluid off + drag"
  if [ -n "$friction" ]; then
    pair="pair_style gran/hooke/history $K $(awk -v k="$K" 'BEGIN {print k / 3}') $gamma 0.0 0.5 0"
    scene="${dim}D Cundall-Strack, fluid off"
  fi
  cat > "$work/bed.in" <<LMP
units lj
atom_style sphere
newton off
comm_modify vel yes
$geometry
create_atoms 1 region fill
group extra id > $n
delete_atoms group extra
set type 1 type/fraction 2 0.5 1234
set type 1 diameter $ds
set type 2 diameter $dl
$mass
$pair
pair_coeff * *
$motion
fix 4 all viscous $B1
neighbor $skin bin
neigh_modify delay 0 every 1 check yes
timestep $dt
thermo 100000
run $settle_steps
LMP
  echo "run $timed_steps" >> "$work/bed.in"
  sed_rates=() lmp_rates=() full_rates=() ratios=() full_ratios=()
  for _ in $(seq "$REPEATS"); do
    s=$("${pin[@]}" $SED bench S-1 "${sets[@]}" --settle "$SETTLE" --seconds "$SECONDS_EACH" --repeats 1 | rate)
    "${pin[@]}" lmp -in "$work/bed.in" -log none -screen "$work/lmp.out" >/dev/null 2>&1 ||
      { tail -5 "$work/lmp.out"; exit 1; }
    l=$(grep -E "^Loop time of" "$work/lmp.out" | tail -n 1 | awk '{printf "%.6g", $12 * $9 / $4}')
    f=$("${pin[@]}" $SED bench S-1-quick "${shape[@]}" --set system.n="$n" --set fluid.phi_skip=0 --settle "$SETTLE" \
          --seconds "$SECONDS_EACH" --repeats 1 | rate)
    sed_rates+=("$s") lmp_rates+=("$l") full_rates+=("$f")
    ratios+=("$(awk -v a="$s" -v b="$l" 'BEGIN {printf "%.6g", a / b}')")
    full_ratios+=("$(awk -v a="$f" -v b="$l" 'BEGIN {printf "%.6g", a / b}')")
  done
  sed_rate=$(echo "${sed_rates[*]}" | median) lmp_rate=$(echo "${lmp_rates[*]}" | median)
  full_rate=$(echo "${full_rates[*]}" | median)
  ratio=$(printf '%.2f' "$(echo "${ratios[*]}" | median)")
  full_ratio=$(printf '%.2f' "$(echo "${full_ratios[*]}" | median)")
  each=$(for k in "${!ratios[@]}"; do printf '%.2f/%.2f ' "${ratios[$k]}" "${full_ratios[$k]}"; done)
  printf "%-26s %7d %13.4g %13.4g %7s %13.4g %7s  %s\n" "$scene" "$n" "$sed_rate" "$lmp_rate" \
    "$ratio" "$full_rate" "$full_ratio" "$each"
  [ -n "$csv" ] && echo "$(date +%F),$commit,$cpu,$lmp_version,$dim,$n,${friction:-none},$REPEATS,$sed_rate,$lmp_rate,$ratio,$full_rate,$full_ratio,${each% }" >> "$csv.part"
done
[ -n "$csv" ] && mv "$csv.part" "$csv"
exit 0
