// Analyses and plots of finished folders: profiles, weibull, plot, phi-layers, mu-eff.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "cmd_phi_layers.hpp"
#include "command.hpp"
#include "core/asperity.hpp"
#include "study/comparison_studies.hpp"
#include "study/onset_study.hpp"
#include "study/plots.hpp"

namespace sedonset {

namespace {

struct MuEffArgs {
  int n = 0;
  double a_over_d = 0.0, mu_eff = 0.0;
  bool forward = true;  ///< --a-over-d given (else --mu-eff)
  bool json = false;
};

/// μ_eff of an asperity cluster from its geometry, or the a/d that gives a wanted μ_eff.
int cmd_mu_eff(const MuEffArgs& a, std::ostream& out, std::ostream& err) {
  try {
    const bool forward = a.forward;
    const double ad = forward ? a.a_over_d : a_over_d_for_mu_eff(a.n, a.mu_eff);
    const double mu = forward ? mu_eff(a.n, ad) : a.mu_eff;
    const ClusterShape c = cluster_shape(a.n, ad);
    if (a.json) {
      nlohmann::ordered_json j{{"n", a.n},
                               {"a_over_d", ad},
                               {"mu_eff", mu},
                               {"d_over_D", c.d},
                               {"a_over_D", c.a},
                               {"inertia_per_mass", c.inertia_per_mass},
                               {"max_a_over_d", max_a_over_d(a.n)}};
      out << j.dump(2) << "\n";
    } else {
      out << fmt::format(
          "n = {}, a/d = {:.6g}: μ_eff = {:.6g}\n  for effective diameter D = 1: asperity diameter d = {:.6g} D, "
          "ring radius a = {:.6g} D, I/m = {:.6g} D² (a disk: 0.125)\n  a/d may range over (0, {:.6g})\n",
          a.n, ad, mu, c.d, c.a, c.inertia_per_mass, max_a_over_d(a.n));
    }
    return 0;
  } catch (const std::invalid_argument& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
}

struct ProfilesArgs {
  std::string dir, out;
  bool no_plot = false;
};

struct WeibullArgs {
  std::vector<std::string> dirs;
  std::string out;
  double theta_c = -1.0;
  int bootstrap = 200;
  bool no_plot = false;
};

struct PlotArgs {
  std::string kind, dir, convention = "study";
  std::vector<std::string> compare;
};

}  // namespace

std::vector<Command> analysis_commands() {
  auto pr = std::make_shared<ProfilesArgs>();
  auto wa = std::make_shared<WeibullArgs>();
  auto pa = std::make_shared<PlotArgs>();
  auto ma = std::make_shared<MuEffArgs>();
  auto mu_opts = std::make_shared<std::pair<CLI::Option*, CLI::Option*>>();  // --a-over-d, --mu-eff
  auto phi = std::make_shared<std::pair<std::string, double>>("", 0.5);      // run folder, --dz
  return {
      {"phi-layers", "φ seen by a run's grains per layer: slab, local probe, without self, layer average (CSV)",
       [phi](CLI::App& c) {
         c.add_option("run_dir", phi->first, "a run folder (config.toml and final.xyz)")->required();
         c.add_option("--dz", phi->second, "layer height, D (default 0.5)")->check(CLI::Range(0.01, 10.0));
       },
       [phi](std::ostream& out, std::ostream& err) { return cmd_phi_layers(phi->first, phi->second, out, err); }},
      {"mu-eff", "geometric friction μ_eff of an asperity cluster (MODEL.md §3), or its inverse",
       [ma, mu_opts](CLI::App& c) {
         c.add_option("--n", ma->n, "asperities per grain, 2 … 5")->required()->check(CLI::Range(2, 5));
         mu_opts->first = c.add_option("--a-over-d", ma->a_over_d, "ring radius over asperity diameter, a/d > 0");
         mu_opts->second = c.add_option("--mu-eff", ma->mu_eff, "wanted μ_eff > 0: prints the a/d that gives it");
         mu_opts->first->excludes(mu_opts->second);
         mu_opts->second->excludes(mu_opts->first);
         c.add_flag("--json", ma->json, "print JSON (keys n, a_over_d, mu_eff, …)");
       },
       [ma, mu_opts](std::ostream& out, std::ostream& err) {
         if (mu_opts->first->count() == 0 && mu_opts->second->count() == 0) {
           err << "sedonset: mu-eff needs --a-over-d X or --mu-eff Y\n";
           return 2;
         }
         ma->forward = mu_opts->first->count() > 0;
         return cmd_mu_eff(*ma, out, err);
       }},
      {"profiles", "bed profiles at Θ ≈ Θc from a finished threshold study: φ, v_x, a_x and mobile-layer figures",
       [pr](CLI::App& c) {
         c.add_option("dir", pr->dir, "the threshold study folder")->required()->check(CLI::ExistingDirectory);
         c.add_option("--out", pr->out, "folder for the outputs (default: the study folder)");
         c.add_flag("--no-plot", pr->no_plot, "write the CSV files only");
       },
       [pr](std::ostream& out, std::ostream& err) {
         return write_profiles(pr->dir, pr->out.empty() ? pr->dir : pr->out, !pr->no_plot, out, err) ? 0 : 1;
       }},
      {"weibull", "weakest-link analysis of finished onset studies: Weibull fit, collapse, size scaling, t_m",
       [wa](CLI::App& c) {
         c.add_option("dirs", wa->dirs, "onset study folders (each holds onset.csv)")
             ->required()
             ->check(CLI::ExistingDirectory);
         c.add_option("--theta-c", wa->theta_c, "Θc of the excess Θ_f − Θc (default: fitted as a parameter)")
             ->check(CLI::PositiveNumber);
         c.add_option("--out", wa->out,
                      "folder for weibull.csv and weibull.png (default: the one folder given, else runs/weibull)");
         c.add_option("--bootstrap", wa->bootstrap, "bootstrap resamples")->check(CLI::Range(10, 100000));
         c.add_flag("--no-plot", wa->no_plot, "write the CSV files only");
       },
       [wa](std::ostream& out, std::ostream& err) {
         std::vector<OnsetRow> rows;
         for (const std::string& d : wa->dirs) {
           std::vector<OnsetRow> r = read_onset_csv(std::filesystem::path(d) / "onset.csv");
           rows.insert(rows.end(), r.begin(), r.end());
         }
         const std::filesystem::path dir = !wa->out.empty()       ? std::filesystem::path(wa->out)
                                           : wa->dirs.size() == 1 ? std::filesystem::path(wa->dirs[0])
                                                                  : std::filesystem::path("runs") / "weibull";
         std::optional<double> tc;
         if (wa->theta_c > 0) tc = wa->theta_c;
         return write_weibull(dir, rows, tc, wa->bootstrap, 8, !wa->no_plot, out, err) ? 0 : 1;
       }},
      {"plot", "redraw a study's plot from its CSV files",
       [pa](CLI::App& c) {
         c.add_option("kind", pa->kind,
                      "shields, sweep, plateaus, weibull, lift, hysteresis, profiles (a study folder), bed (a "
                      "final.xyz) or movie (a run folder with trajectory.xyz: movie.mp4 with ffmpeg, else movie.gif, "
                      "and movie-strip.png)")
             ->required()
             ->check(CLI::IsMember(
                 {"shields", "sweep", "bed", "plateaus", "weibull", "lift", "hysteresis", "profiles", "movie"}));
         c.add_option("dir", pa->dir, "the study folder, or for bed the .xyz file (writes bed.png beside it)")
             ->required()
             ->check(CLI::ExistingPath);
         c.add_option("--convention", pa->convention, "Re* axis: study or stokes")
             ->check(CLI::IsMember({"study", "stokes"}));
         c.add_option("--compare", pa->compare,
                      "shields: more threshold study folders on the same axes (repeatable); writes "
                      "shields-compare.png")
             ->check(CLI::ExistingDirectory)
             ->allow_extra_args(false);
       },
       [pa](std::ostream&, std::ostream& err) {
         std::string extra = pa->kind == "shields" ? "--convention " + pa->convention : "";
         if (!pa->compare.empty() && pa->kind != "shields") {
           err << "sedonset: plot --compare: only the shields plot compares studies\n";
           return 2;
         }
         for (const std::string& c : pa->compare) extra += " --compare " + shell_quote(c);
         if (pa->kind == "bed") extra = "'" + (std::filesystem::path(pa->dir).parent_path() / "bed").string() + "'";
         return draw_plot(pa->kind, pa->dir, extra, err) ? 0 : 1;
       }},
  };
}

}  // namespace sedonset
