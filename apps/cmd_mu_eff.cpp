// `sedonset mu-eff`: the geometric friction of an asperity cluster, or its inverse (MODEL.md §3).
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <utility>

#include "command.hpp"
#include "core/asperity.hpp"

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

}  // namespace

Command mu_eff_command() {
  auto ma = std::make_shared<MuEffArgs>();
  auto mu_opts = std::make_shared<std::pair<CLI::Option*, CLI::Option*>>();  // --a-over-d, --mu-eff
  return {"mu-eff", "geometric friction μ_eff of an asperity cluster (MODEL.md §3), or its inverse",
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
          }};
}

}  // namespace sedonset
