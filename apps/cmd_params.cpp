// `sedonset params`: the fluid coefficients and time scales of one (Θ, Re*) (MODEL.md §2).
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "command.hpp"
#include "fluid/fluid_params.hpp"

namespace sedonset {

namespace {

struct ParamsArgs {
  int dim = 3;
  double theta = 0, re_star = 0, density_ratio = 3.0, lift = 0.0;
  std::string drag = "quadratic", convention = "study";
  bool json = false;
};

int cmd_params(const ParamsArgs& a, std::ostream& out) {
  FluidInputs in;
  in.theta = a.theta;
  in.re_star = a.re_star;
  in.drag = a.drag == "linear" ? Drag::kLinear : Drag::kQuadratic;
  in.density_ratio = a.density_ratio;
  in.lift = a.lift;
  in.convention = a.convention == "stokes" ? ReStarConvention::kStokes : ReStarConvention::kStudy;
  const FluidCoefficients c = derive_coefficients(in);
  const FluidProfile prof{a.dim == 2 ? 0.5 : 0.42, 0.70, 5.0};
  const double u_top = c.v0 * (a.dim == 2 ? prof.f2(0.0) : prof.f3(0.0));
  if (a.json) {
    nlohmann::ordered_json j{{"dim", a.dim},
                             {"theta", a.theta},
                             {"re_star", a.re_star},
                             {"drag", a.drag},
                             {"density_ratio", a.density_ratio},
                             {"lift", a.lift},
                             {"re_star_convention", a.convention}};
    for (const NamedValue& nv : named_values(c)) j[nv.name] = nv.value;
    j["u_clear"] = u_top;
    out << j.dump(2) << "\n";
    return 0;
  }
  out << fmt::format("Θ = {:g}, Re* = {:g} ({} convention), {} drag, s = {:g}, λ = {:g}\n", a.theta, a.re_star,
                     a.convention, a.drag, a.density_ratio, a.lift);
  auto row = [&](const char* k, double v, const std::string& what) {
    out << fmt::format("  {:<15} {:<14.6g} {}\n", k, v, what);
  };
  for (const NamedValue& nv : named_values(c)) row(nv.name, nv.value, nv.meaning);
  row("u_clear", u_top, fmt::format("fluid velocity where φ = 0, v0 f(0) ({}D profile), sqrt(g'D)", a.dim));
  return 0;
}

}  // namespace

Command params_command() {
  auto pa = std::make_shared<ParamsArgs>();
  return {
      "params", "print the fluid coefficients and time scales of (Θ, Re*)",
      [pa](CLI::App& c) {
        c.add_option("--dim", pa->dim, "2 or 3")->check(CLI::IsMember({2, 3}));
        c.add_option("--theta", pa->theta, "Shields number Θ > 0")->required()->check(CLI::PositiveNumber);
        c.add_option("--re-star", pa->re_star, "shear Reynolds number Re* > 0")->required()->check(CLI::PositiveNumber);
        c.add_option("--drag", pa->drag, "linear or quadratic")->check(CLI::IsMember({"linear", "quadratic"}));
        c.add_option("--density-ratio", pa->density_ratio, "s = ρ_g/ρ_f > 1")->check(CLI::Range(1.0 + 1e-12, 1e6));
        c.add_option("--lift", pa->lift, "λ = F_l/F_d ≥ 0")->check(CLI::Range(0.0, 100.0));
        c.add_option("--convention", pa->convention, "Re* convention: study or stokes")
            ->check(CLI::IsMember({"study", "stokes"}));
        c.add_flag("--json", pa->json, "print JSON");
      },
      [pa](std::ostream& out, std::ostream&) { return cmd_params(*pa, out); }};
}

}  // namespace sedonset
