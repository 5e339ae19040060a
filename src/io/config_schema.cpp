// Every configuration key: unit, default, allowed range. Units are those of MODEL.md §1
// (D, m, g', t0 = sqrt(D/g')) unless a key says otherwise.
#include <fmt/format.h>

#include <limits>

#include "io/config.hpp"

namespace sedonset {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

KeySpec real(std::string key, double d2, double d3, double lo, double hi, bool lo_open, bool hi_open, std::string unit,
             std::string doc) {
  return {std::move(key),  Kind::kReal,   Missing::kDefault, d2, d3, lo, hi, lo_open, hi_open, {}, 0,
          std::move(unit), std::move(doc)};
}
KeySpec real1(std::string key, double d, double lo, double hi, bool lo_open, bool hi_open, std::string unit,
              std::string doc) {
  return real(std::move(key), d, d, lo, hi, lo_open, hi_open, std::move(unit), std::move(doc));
}
KeySpec special(std::string key, Kind kind, Missing missing, double lo, double hi, bool lo_open, bool hi_open,
                std::string unit, std::string doc) {
  return {std::move(key), kind, missing, std::nullopt,    std::nullopt,  lo, hi, lo_open,
          hi_open,        {},   0,       std::move(unit), std::move(doc)};
}
KeySpec integer(std::string key, std::int64_t d, double lo, double hi, std::string unit, std::string doc) {
  return {std::move(key),  Kind::kInt,    Missing::kDefault, Value{d}, Value{d}, lo, hi, false, false, {}, 0,
          std::move(unit), std::move(doc)};
}
KeySpec choice(std::string key, std::string d, std::vector<std::string> choices, std::string doc) {
  return {std::move(key),
          Kind::kChoice,
          Missing::kDefault,
          Value{d},
          Value{d},
          0,
          0,
          false,
          false,
          std::move(choices),
          0,
          "",
          std::move(doc)};
}
KeySpec flag(std::string key, bool d, std::string doc) {
  return {std::move(key), Kind::kBool, Missing::kDefault, Value{d}, Value{d}, 0, 0, false, false, {}, 0, "",
          std::move(doc)};
}
KeySpec list(std::string key, Kind kind, double lo, double hi, bool lo_open, std::string unit, std::string doc) {
  return {std::move(key),  kind,          Missing::kOptional, std::nullopt, std::nullopt, lo, hi, lo_open, false, {}, 0,
          std::move(unit), std::move(doc)};
}
KeySpec only(KeySpec k, int dim) {
  k.only_dim = dim;
  return k;
}
KeySpec extension(KeySpec k) {
  k.extension = true;
  return k;
}
}  // namespace

const std::vector<KeySpec>& schema() {
  static const std::vector<KeySpec> keys = {
      integer("system.dim", 3, 2, 3, "", "2 = disks, 3 = spheres"),
      integer("system.n", 400, 2, 1e7, "", "number of grains (half small, half large)"),
      real("system.size_ratio", 1.4, 1.2, 1.0, 3.0, false, false, "", "diameter ratio D_l/D_s"),
      real1("system.fill_height", 5.0, 0.0, 1e4, true, false, "D", "fill height H that sets the lateral size"),
      real("system.phi_bed", 0.82, 0.60, 0.0, 1.0, true, true, "",
           "nominal bed packing fraction that sets the lateral size"),
      special("system.lx", Kind::kReal, Missing::kDerived, 1.0, 1e6, false, false, "D",
              "stream-wise box length (derived from n, fill_height, phi_bed when not given)"),
      only(special("system.ly", Kind::kReal, Missing::kDerived, 1.0, 1e6, false, false, "D",
                   "cross-stream box length, 3D (= lx when neither is given)"),
           3),
      real1("system.lattice_spacing", 1.0, 1.0, 4.0, false, false, "",
            "initial lattice spacing as a multiple of the smallest allowed (D_l, or a cluster's outer diameter)"),
      real1("system.lattice_z0", 0.0, 0.0, 1e4, false, false, "D",
            "gap between the floor and the initial lattice (its lowest centres at this + half a spacing)"),
      flag("system.floor", true, "rigid floor at z = 0 (false only for verification runs)"),
      real1("system.gravity", 1.0, 0.0, 100.0, false, false, "g'",
            "gravity (1 by definition of the units; 0 for verification)"),

      {"contact.stiffness",
       Kind::kRealOrAuto,
       Missing::kDefault,
       Value{5000.0},
       Value{5000.0},
       0.0,
       1e9,
       true,
       false,
       {},
       0,
       "m g'",
       "normal stiffness K (results must not depend on it; paper: > 3000), or \"auto\": the smallest K ≥ "
       "contact.stiffness_floor at which a head-on impact of two large grains at the clear-fluid speed f(0) v0 "
       "(an onset ramp: at its highest Θ) overlaps at most contact.auto_overlap (docs/USAGE.md \"Blow-ups\")"},
      real1("contact.stiffness_floor", 5000.0, 0.0, 1e9, true, false, "m g'",
            "the smallest K that contact.stiffness = \"auto\" picks"),
      real1("contact.auto_overlap", 0.1, 0.0, 0.5, true, false, "",
            "largest overlap fraction of that impact, for contact.stiffness = \"auto\""),
      real1("contact.restitution", 0.9, 0.0, 1.0, true, false, "",
            "normal restitution e_n of a head-on collision of mean grains"),
      choice("contact.friction", "none", {"none", "cundall-strack", "asperity"},
             "tangential force: none, Cundall–Strack friction (spring k_t = K/(3 D_ij), Coulomb cap μ K ξ), or "
             "asperity clusters (2D: shape makes the tangential forces)"),
      choice("contact.damping", "normal", {"normal", "relative"},
             "dissipative force −γ m_ij times the normal part of v_i − v_j (normal), or times the whole relative "
             "velocity, which also damps sliding (relative; contact.friction = \"none\" only)"),
      real1("contact.mu", 0.5, 0.0, 100.0, false, false, "",
            "Coulomb friction coefficient μ of contact.friction = \"cundall-strack\""),
      extension(choice("contact.restitution_model", "constant", {"constant", "stokes"},
                       "restitution of every contact: contact.restitution (constant), or e_dry exp(−β/St) from the "
                       "Stokes number St = (s + ½) v D_ij/(9 ν) of the impact's normal speed v at first touch, no "
                       "rebound below St_c, e_dry = contact.restitution (stokes; MODEL.md §3)")),
      extension(real1("contact.stokes_beta", 35.0, 0.0, 1e6, false, false, "",
                      "β of contact.restitution_model = \"stokes\" (Legendre et al. 2006: 35)")),
      extension(real1("contact.stokes_critical", 10.0, 0.0, 1e6, false, false, "",
                      "St_c below which a contact does not rebound (critical damping) under "
                      "contact.restitution_model = \"stokes\" (Joseph et al. 2001: 10)")),

      only(integer("grain.asperities", 3, 2, 5, "", "asperities n per grain (contact.friction = \"asperity\")"), 2),
      only(real1("grain.a_over_d", 0.4, 0.0, 10.0, true, false, "",
                 "ring radius a over asperity diameter d (sets μ_eff; `sedonset mu-eff`)"),
           2),
      only(special("grain.mu_eff", Kind::kReal, Missing::kOptional, 0.0, 1e6, true, false, "",
                   "wanted geometric friction μ_eff: replaces grain.a_over_d (solved for a/d)"),
           2),

      flag("fluid.enabled", true, "apply the model fluid (false: gravity and contacts only)"),
      choice("fluid.flow", "model", {"model", "still"},
             "model: u = v0 f(φ) x̂; still: fluid at rest, drag only (settling, benchmarks)"),
      special("fluid.theta", Kind::kReal, Missing::kRequired, 0.0, 100.0, true, false, "",
              "Shields number Θ (not used by onset ramps, which start at onset.theta_prep)"),
      special("fluid.re_star", Kind::kReal, Missing::kRequired, 0.0, 1e7, true, false, "",
              "shear Reynolds number Re*, in fluid.re_star_convention"),
      choice("fluid.drag", "quadratic", {"linear", "quadratic"}, "drag law: B2 = 0, or B2 = 0.3 m/(s D)"),
      real1("fluid.density_ratio", 3.0, 1.0, 1e6, true, false, "", "s = ρ_g/ρ_f (sets B2 and the stokes convention)"),
      real1("fluid.lift", 0.0, 0.0, 100.0, false, false, "", "lift/drag ratio λ = F_l/F_d"),
      real("fluid.phi_t", 0.5, 0.42, 0.0, 1.0, true, true, "", "packing fraction φ_t of the fluid profile"),
      only(real1("fluid.phi_m", 0.70, 0.0, 1.0, true, false, "",
                 "packing fraction φ_m where the 3D fluid velocity vanishes"),
           3),
      real1("fluid.b", 5.0, 0.0, 100.0, true, false, "", "decay rate b of the fluid profile"),
      choice("fluid.phi", "local", {"local", "others", "centres", "layer"},
             "packing fraction seen by a grain: its probe's covered fraction (local); the same without the grain "
             "itself (others); whole grains whose centres lie in the probe (centres); the probe's covered fraction "
             "averaged horizontally at the grain's height (layer)"),
      special("fluid.f_max", Kind::kReal, Missing::kOptional, 0.0, 1e6, true, false, "",
              "cap on the fluid profile f(φ) (absent: none; f(0) = 12.2 in 2D, 10.6 in 3D at the defaults)"),
      integer("fluid.phi_interval", 2, 1, 1000, "steps",
              "steps between refreshes of φ (φ changes on the rearrangement time scale; docs/PERFORMANCE.md: interval "
              "study)"),
      real1("fluid.phi_skip", 0.01, 0.0, 0.5, false, false, "D",
            "a scheduled φ refresh is skipped while no grain has moved this far since the last refresh, so φ is "
            "never staler than that motion (a bed at rest keeps its φ; docs/MODEL.md §4, docs/VALIDATION.md "
            "\"fluid.phi_skip\"); 0 = every scheduled refresh is made (the exact model of before 2026-12-22)"),
      choice("fluid.phi_skip_scope", "bed", {"bed", "grain"},
             "with fluid.phi_skip = δ: skip a refresh of the whole bed while no grain has moved δ (bed), or "
             "recompute only the probe pairs of the grains moved δ/2 since their own last refresh (grain; the same "
             "bound on stale φ, for beds where a few grains move)"),
      real1("fluid.layer_dz", 0.25, 0.01, 10.0, false, false, "D",
            "bin height of the slab profile φ(z) that fluid.phi = \"layer\" averages over the probe"),
      choice("fluid.re_star_convention", "study", {"study", "stokes"},
             "Re* = √3 τ_ν/τ_Θ (study), or u*D/ν for the grain's Stokes drag (stokes)"),
      extension(choice("fluid.profile", "study", {"study", "wall"},
                       "the mean flow a grain sees: the study's v0 f(φ) (study), or the law of the wall, u* ⟨u⁺(z⁺)⟩ "
                       "over the grain, z⁺ from the bed's zero plane (wall; MODEL.md §12; needs "
                       "fluid.re_star_convention = \"stokes\")")),
      extension(real1("fluid.kappa", 0.41, 0.0, 1.0, true, false, "",
                      "von Kármán's constant κ of the wall law (Reichardt 1951)")),
      extension(real1("fluid.reichardt_c", 7.8, 0.0, 100.0, false, false, "",
                      "Reichardt's constant C of the smooth-bed wall law (Reichardt 1951)")),
      extension(real1("fluid.roughness", 1.0, 0.0, 100.0, true, false, "D",
                      "equivalent roughness k_s of the rough-bed wall law (Wiberg & Smith 1987: k_s = D)")),
      extension(real1("fluid.smooth_below", 5.0, 0.0, 1e6, true, false, "",
                      "k_s⁺ = k_s u*/ν up to which the bed is hydraulically smooth (Nikuradse 1933: 5)")),
      extension(real1("fluid.rough_above", 70.0, 0.0, 1e6, true, false, "",
                      "k_s⁺ from which the bed is fully rough (Nikuradse 1933: 70); the wall law blends the smooth "
                      "and rough laws between the two by a smoothstep in ln k_s⁺ (equal values: a switch)")),
      extension(
          choice("fluid.lift_model", "study", {"study", "wiberg-smith"},
                 "lift: the study's λ (B1_i v0 + B2_i v0²) l_i (study, set by fluid.lift), or Wiberg & Smith's "
                 "C_l ½ ρ_f (u_t² − u_b²) π D_i²/4 from the profile at the grain's top and bottom (wiberg-smith)")),
      extension(real1("fluid.lift_coefficient", 0.2, 0.0, 10.0, false, false, "",
                      "lift coefficient C_l of fluid.lift_model = \"wiberg-smith\" (Wiberg & Smith 1987: 0.2)")),
      extension(choice("fluid.turbulence", "none", {"none", "stress", "field"},
                       "turbulent fluctuations: none; the whole bed's driving stress Θ X(t), X log-normal of unit "
                       "mean, ln X an Ornstein–Uhlenbeck process (stress); or a velocity u′(x, t) from random Fourier "
                       "modes added to the flow each grain sees (field); MODEL.md §12")),
      extension(real1("fluid.turbulence_intensity", 0.4, 0.0, 10.0, false, false, "",
                      "fluid.turbulence = \"stress\": relative standard deviation of Θ(t)/Θ (wall shear stress: "
                      "0.4, Alfredsson et al. 1988)")),
      extension(real1("fluid.turbulence_time", 0.1353, 0.0, 1e6, true, false, "D/u*",
                      "correlation time of the fluctuations: of ln X (stress), the integral time of u′ (field) "
                      "(0.33 κ D/u*, the eddy lifetime at z = D of Maurin et al. 2015)")),
      extension(real1("fluid.turbulence_length", 2.0, 0.0, 1e6, true, false, "D",
                      "fluid.turbulence = \"field\": integral length of u′'s spatial correlation (\"a few D\": a "
                      "choice, not a measured value)")),
      extension(real1("fluid.turbulence_sigma_u", 2.30, 0.0, 100.0, false, false, "u*",
                      "fluid.turbulence = \"field\": streamwise intensity σ_u (Nezu & Nakagawa 1993 near the bed: "
                      "2.30 u*)")),
      extension(real1("fluid.turbulence_sigma_w", 1.27, 0.0, 100.0, false, false, "u*",
                      "fluid.turbulence = \"field\": vertical intensity σ_w (Nezu & Nakagawa 1993 near the bed: "
                      "1.27 u*)")),
      extension(real1("fluid.turbulence_reynolds_stress", 1.0, 0.0, 1e4, false, false, "u*²",
                      "fluid.turbulence = \"field\": −⟨u′_x u′_z⟩ (near the bed the bed's stress, 1 u*²); at most "
                      "σ_u σ_w")),
      extension(integer("fluid.turbulence_modes", 32, 1, 1e5, "",
                        "fluid.turbulence = \"field\": random Fourier modes of the field")),

      special("physical.diameter", Kind::kReal, Missing::kOptional, 0.0, kInf, true, true, "m",
              "grain diameter (physical input form)"),
      special("physical.grain_density", Kind::kReal, Missing::kOptional, 0.0, kInf, true, true, "kg/m³",
              "grain density"),
      special("physical.fluid_density", Kind::kReal, Missing::kOptional, 0.0, kInf, true, true, "kg/m³",
              "fluid density"),
      special("physical.viscosity", Kind::kReal, Missing::kOptional, 0.0, kInf, true, true, "m²/s",
              "kinematic viscosity ν"),
      special("physical.u_star", Kind::kReal, Missing::kOptional, 0.0, kInf, true, true, "m/s", "shear velocity u*"),
      special("physical.g", Kind::kReal, Missing::kOptional, 0.0, kInf, true, true, "m/s²",
              "gravitational acceleration (default 9.81)"),

      choice("run.protocol", "cessation", {"cessation", "onset"},
             "cessation (mobile → static at fixed Θ) or onset (static bed, Θ ramped up; [onset] keys)"),
      real1("run.t_max", 1000.0, 0.0, 1e9, true, false, "t0",
            "longest run time (onset: of the cessation run that prepares the bed)"),
      real1("run.t_max_advective", 0.0, 0.0, 1e9, false, false, "D/v0",
            "floor on the run length in advective units: a run lasts up to max(run.t_max, this × D/v0) (low Re*: "
            "grains move at ≈ v0 ≪ sqrt(g'D); docs/USAGE.md \"Run length\"); 0 = off"),
      real1("run.t_max_collisions", 0.0, 0.0, 1e12, false, false, "τ_c",
            "floor on the run length in collision times, which follows K (the study ran about 10^6 τ_c whatever "
            "its K): a run lasts up to max(run.t_max, run.t_max_advective D/v0, this × τ_c); 0 = off"),
      integer("run.seed", 1, 0, 9.2e18, "", "random seed of the lattice order and initial velocities"),
      choice("run.integrator", "verlet", {"verlet", "gear6"},
             "velocity Verlet with predicted velocity, or Gear's sixth-order predictor-corrector"),
      real1("run.steps_per_collision", 30.0, 5.0, 1e5, false, false, "", "dt = τ_c / steps_per_collision"),
      real1("run.a_thresh", 0.1, 0.0, 1e3, true, false, "g'", "stopped when max |a_i| is below this ..."),
      real1("run.v_thresh", 1e-3, 0.0, 1.0, true, false, "v0", "... and max |v_i| below this (units of v0)"),
      real1("run.check_interval", 1.0, 0.0, 1e6, true, false, "t0", "time between stop checks"),
      extension(choice("run.stop_verdict", "instantaneous", {"instantaneous", "window-mean"},
                       "how a check decides the bed has stopped: max |a_i| and max |v_i| at the check (instantaneous, "
                       "the study's), or every grain's mean speed since the previous check below run.v_thresh, the "
                       "acceleration not tested (window-mean: for a fluctuating drive, fluid.turbulence, under which "
                       "a bed at rest vibrates; MODEL.md §6)")),
      extension(real1("run.stop_window", 0.0, 0.0, 1e9, false, false, "D/v0",
                      "window W of run.stop_verdict = \"window-mean\": the bed has stopped when no grain has "
                      "moved run.v_thresh × W over the last W (with the default run.v_thresh, 0.01 D for W = 10 "
                      "D/v0); units of t0 without the fluid; 0 = one check interval")),
      real1("run.v_init", 0.05, 0.0, 10.0, false, false, "sqrt(g'D)", "spread of the initial random velocities"),
      real1("run.skin", 0.3, 0.01, 5.0, false, false, "D", "neighbor-list skin (numerics only)"),
      real1("run.near_skin", 0.02, 0.0, 5.0, false, false, "D",
            "round grains: the contact pass tests only the listed pairs within D_ij + a margin of at least "
            "this, adapted to the bed's speed up to run.skin (numerics only: the same bits for any value; 0, or "
            "a value of at least run.skin: every listed pair)"),
      integer("run.sort_interval", 8, 0, 1e6, "builds",
              "neighbor-list builds between spatial re-sorts of the grains (0: never; numerics only)"),

      // The onset ramp (MODEL.md §6), run.protocol = "onset".
      real1("onset.theta_prep", 0.033, 0.0, 100.0, true, false, "",
            "Θ of the cessation run that prepares the static bed"),
      special("onset.theta_start", Kind::kReal, Missing::kOptional, 0.0, 100.0, true, false, "",
              "first Θ of the ramp (default: onset.theta_prep)"),
      real1("onset.theta_max", 1.0, 0.0, 100.0, true, false, "",
            "top of the ramp: a bed still static there is censored"),
      real1("onset.step", 0.05, 0.0, 0.05, true, false, "", "ramp step ΔΘ/Θ (the study: ΔΘ ≤ 0.05 Θ)"),
      real1("onset.dwell", 20.0, 0.0, 1e7, true, false, "t0", "time at each Θ level"),
      real1("onset.hold_max", 100.0, 0.0, 1e7, true, false, "t0",
            "motion that lasts this long at one level is sustained: the bed failed (Θ_f)"),
      real1("onset.t_m_fraction", 0.9, 0.0, 1.0, true, true, "",
            "t_m: time from the failure hold's start until q first reaches this fraction of its later mean"),
      integer("onset.prep_attempts", 5, 1, 1000, "",
              "cessation runs (seeds run.seed + 1000003 k) tried to get a bed that stops"),
      special("onset.bed", Kind::kText, Missing::kOptional, 0.0, 0.0, false, false, "",
              "a prepared bed: an onset run's bed.ckpt (its whole state, springs included) or extended XYZ (a "
              "run's bed.xyz); start the ramp from it, no preparation"),

      real1("output.interval", 1.0, 0.0, 1e6, true, false, "t0",
            "time between rows of timeseries.csv and profile samples"),
      real1("output.trajectory_interval", 0.0, 0.0, 1e9, false, false, "t0",
            "time between frames of trajectory.xyz (extended XYZ for OVITO and ASE; docs/USAGE.md \"Trajectories and "
            "movies\"); 0 = off"),
      real1("output.checkpoint_interval", 0.0, 0.0, 1e12, false, false, "t0",
            "simulated time between checkpoints of a run (docs/USAGE.md \"Checkpoints\"); 0 = none by simulated time"),
      real1("output.checkpoint_wall", 600.0, 0.0, 1e9, false, false, "s",
            "wall-clock time between checkpoints of a run; 0 = none by wall time (SIGTERM and SIGINT "
            "always write one)"),
      real1("output.average_window", 0.1, 0.0, 1.0, true, false, "",
            "final fraction of the run averaged for q_star, profiles and z_max"),
      real1("output.profile_dz", 0.25, 0.01, 10.0, false, false, "D", "bin height of profiles.csv"),
      special("output.profile_height", Kind::kReal, Missing::kDerived, 0.0, 1e6, true, false, "D",
              "top of profiles.csv (derived: 2 fill_height + 2 when not given)"),

      // Study settings (MODEL.md §8): read by the study commands, ignored by `run`.
      integer("study.members", 10, 1, 10000, "", "runs per (Θ, Re*) level; seeds run.seed + 0 … members − 1"),
      real1("study.mobile_fraction", 0.5, 0.0, 1.0, true, false, "",
            "a level is mobile when at least this fraction of its members still move, a blown-up member counting as "
            "moving with study.blowup = \"mobile\" (MODEL.md §8: 0.5)"),
      flag("study.early_verdict", false,
           "threshold searches: a level ends once its members 0 … j − 1 decide the verdict whatever the others "
           "would give, and the others are not run (or stopped at their next check if running); the same Θc and "
           "bracket, fewer runs, and a level's statistics (fraction moving, mean t_s, q*, the fits) from the "
           "deciding members only"),
      choice("study.blowup", "mobile", {"mobile", "error"},
             "a run that blew up (contacts too soft for its grains' speed) is in motion and votes \"moving\" "
             "(mobile), or does not vote and a level whose every member blew up stops the study (error)"),
      real1("study.hazard_range", 0.5, 0.0, 100.0, true, false, "",
            "the arrest hazard of threshold.csv is fitted to the levels within a factor 1 + this of the search's Θc"),
      real1("study.arrest_delay", 0.0, 0.0, 1e12, false, false, "t0",
            "settling delay t_d of the arrest hazard: the time at risk counts from t_d on (MODEL.md §8)"),
      real1("study.tol", 0.05, 1e-3, 1.0, false, false, "",
            "relative bracket width Θ_hi/Θ_lo − 1 at which bisection stops; with study.search = \"hazard\", the "
            "relative width 2σ/Θc(T) of the 68 % interval of Θc(T) at which the search stops"),
      // The hazard-guided search's keys: extensions, so that a bisection study's resolved
      // config.toml stays what it was.
      extension(choice(
          "study.search", "bisection", {"bisection", "hazard"},
          "threshold searches: bisect the bracket on each level's verdict (bisection), or bisect until the arrest "
          "hazard can be fitted and then place each level where it narrows the interval of Θc(T) most per "
          "expected run time (hazard; MODEL.md §8)")),
      extension(integer("study.max_levels", 20, 3, 1000, "",
                        "study.search = \"hazard\": Θ levels per Re* at most; a search that reaches it before its "
                        "target ends \"unconverged\"")),
      extension(real1("study.search_time", 0.0, 0.0, 1e12, false, false, "t0",
                      "study.search = \"hazard\": the observation time T of the Θc(T) it narrows; 0 = the run length "
                      "at Θc(T) itself (the observation time of the bisection's Θc)")),
      real1("study.theta_lo", 0.05, 0.0, 100.0, true, false, "", "first guess of a static Θ (bracket start)"),
      real1("study.theta_hi", 0.5, 0.0, 100.0, true, false, "", "first guess of a mobile Θ (bracket start)"),
      real1("study.theta_min", 1e-3, 0.0, 100.0, true, false, "", "the bracket is not extended below this Θ"),
      real1("study.theta_max", 10.0, 0.0, 100.0, true, false, "", "the bracket is not extended above this Θ"),
      integer("study.fit_levels", 0, 0, 20, "",
              "extra Θ levels on each side of the final bracket, for the power-law fits of Θc"),
      real1("study.re_star_min", 0.05, 0.0, 1e7, true, false, "", "smallest Re* of the default Re* list"),
      real1("study.re_star_max", 1000.0, 0.0, 1e7, true, false, "", "largest Re* of the default Re* list"),
      integer("study.re_star_points", 8, 1, 1000, "",
              "Re* values of the default list, log-spaced from re_star_min to re_star_max"),
      choice("study.size_axis", "length", {"length", "fill"},
             "`sedonset onset` sizes: stream-wise length W (n from the fill height) or fill height H (n from the box)"),
      special("study.size_min", Kind::kReal, Missing::kOptional, 1.0, 1e5, false, false, "D",
              "smallest size of the onset study (absent: the config's own box only)"),
      special("study.size_max", Kind::kReal, Missing::kOptional, 1.0, 1e5, false, false, "D",
              "largest size of the onset study"),
      integer("study.size_points", 1, 1, 100, "", "sizes, log-spaced from size_min to size_max"),
      integer(
          "study.bootstrap", 200, 10, 100000, "",
          "bootstrap resamples: the Weibull fit's intervals and goodness-of-fit test, the lift constant's interval"),
      // The studies' lists: each command-line list is shorthand for one of these
      // (`--re-star 0.1,1` is `--set study.re_stars=[0.1,1]`), so a study folder's
      // config.toml reproduces the whole study.
      list("study.re_stars", Kind::kRealList, 0.0, 1e7, true, "",
           "the Re* values of a study (--re-star; absent: re_star_points log-spaced from re_star_min to "
           "re_star_max; plateaus 0.1 and 100; onset fluid.re_star)"),
      list("study.thetas", Kind::kRealList, 0.0, 100.0, true, "", "the Θ values of `sweep` (--theta)"),
      list("study.observation_times", Kind::kRealList, 0.0, 1e12, true, "t0",
           "observation times T of threshold studies: threshold.csv gives Θc(T), the Θ at which half the beds "
           "still move after T, under the fitted arrest hazard (--observation-time; MODEL.md §8)"),
      list("study.mu", Kind::kRealList, 0.0, 100.0, false, "",
           "plateaus: Cundall–Strack μ values (--mu; absent, with no materials: 1e-4, 0.01, 0.1, 0.3, 1, 5)"),
      list("study.materials", Kind::kTextList, 0, 0, false, "",
           "plateaus: asperity materials \"n:a/d\" (--materials; absent, with no μ: the study's 13, in 2D)"),
      list("study.vary", Kind::kTextList, 0, 0, false, "",
           "threshold: axes \"KEY=v1,v2,…\" whose cartesian product makes the groups (--vary)"),
      list("study.lambdas", Kind::kRealList, 0.0, 100.0, false, "",
           "lift: λ values, 0 among them (--lambda; absent: 0, 1, 2, 3)"),
      list("study.restitutions", Kind::kRealList, 0.0, 1.0, true, "",
           "hysteresis: e_n values (--restitution; absent: 0.1, 0.2, 0.5, 0.8, 0.9)"),
      list("study.sizes", Kind::kRealList, 1.0, 1e5, false, "D",
           "onset: W or H values of the beds (--sizes; absent: size_points from size_min to size_max)"),
      list("study.onset_sizes", Kind::kRealList, 1.0, 1e5, false, "D",
           "hysteresis: W or H of the onset beds (--onset-sizes; absent: the config's box)"),
      list("study.cessation_set", Kind::kTextList, 0, 0, false, "",
           "hysteresis: \"KEY=VALUE\" overrides for the cessation searches alone, e.g. a longer bed or run cap "
           "than the onset ramps' (--cessation-set)"),
      integer("study.onset_members", 0, 0, 100000, "",
              "hysteresis: onset ramps per (e_n, Re*) (--onset-members; 0: study.members)"),
      special("study.theta_c", Kind::kReal, Missing::kOptional, 0.0, 100.0, true, false, "",
              "onset: Θc of the Weibull excess Θ_f − Θc (--theta-c; absent: fitted)"),
      special("study.reference", Kind::kText, Missing::kOptional, 0, 0, false, false, "",
              "hysteresis: a second config whose cessation Θc is compared (--reference)"),
      list("study.beds", Kind::kTextList, 0, 0, false, "",
           "onset: a prepared bed file (bed.ckpt or bed.xyz) per member (--bed)"),
  };
  return keys;
}

const KeySpec* find_key(std::string_view key) {
  for (const KeySpec& k : schema())
    if (k.key == key) return &k;
  return nullptr;
}

std::string schema_markdown() {
  std::string out = "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const KeySpec& k : schema()) {
    std::string def;
    switch (k.missing) {
      case Missing::kRequired:
        def = "required";
        break;
      case Missing::kDerived:
        def = "derived";
        break;
      case Missing::kOptional:
        def = "—";
        break;
      case Missing::kDefault:
        def = format_value(*k.default_3d);
        if (format_value(*k.default_2d) != def) def = format_value(*k.default_2d) + " (2D), " + def + " (3D)";
        break;
    }
    std::string allowed;
    if (k.kind == Kind::kChoice) {
      for (const auto& c : k.choices) allowed += (allowed.empty() ? "" : ", ") + ("`" + c + "`");
    } else if (k.kind == Kind::kBool) {
      allowed = "true, false";
    } else if (k.kind == Kind::kTextList) {
      allowed = "a list of strings";
    } else if (k.kind == Kind::kText) {
      allowed = "a file path";
    } else {
      auto num = [&](double v) { return v == kInf ? std::string("∞") : fmt::format("{:g}", v); };
      allowed =
          fmt::format("{}{}, {}{}", k.lo_open ? "(" : "[", num(k.lo), num(k.hi), k.hi_open || k.hi == kInf ? ")" : "]");
      if (k.kind == Kind::kInt) allowed += " integer";
      if (k.kind == Kind::kRealOrAuto) allowed = "`auto` or " + allowed;
      if (k.kind == Kind::kRealList) allowed = "a list, each in " + allowed;
    }
    if (k.only_dim) allowed += fmt::format("; {}D only", k.only_dim);
    out += fmt::format("| `{}` | {} | {} | {} | {} |\n", k.key, k.unit.empty() ? "–" : k.unit, def, allowed, k.doc);
  }
  return out;
}

}  // namespace sedonset
