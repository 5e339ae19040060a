#include "study/plateau_study.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "core/asperity.hpp"
#include "io/files.hpp"

namespace sedonset {

std::vector<PlateauSetting> plateau_settings(std::vector<double> mu, std::vector<std::string> materials, int dim,
                                             std::vector<std::string>& errors) {
  if (mu.empty() && materials.empty()) {
    mu = {1e-4, 1e-2, 0.1, 0.3, 1.0, 5.0};  // MODEL.md §9: μ from 1e-4 to 5
    if (dim == 2)                           // MODEL.md §9's asperity materials
      materials = {"2:0.1", "2:0.2",  "2:0.4", "3:0.2", "3:0.4", "3:0.5", "3:0.75",
                   "4:0.5", "4:0.75", "4:1",   "5:0.1", "5:0.4", "5:0.6"};
  }
  std::vector<PlateauSetting> out;
  for (double m : mu) {
    if (!(m >= 0.0 && m <= 100.0)) {
      errors.push_back(fmt::format("--mu {:g}: every μ must be in [0, 100]", m));
      continue;
    }
    PlateauSetting p;
    p.label = fmt::format("cs_mu{:g}", m);
    p.friction = "cundall-strack";
    p.mu = m;
    p.overrides = {"contact.friction=\"cundall-strack\"", fmt::format("contact.mu={:.17g}", m)};
    out.push_back(p);
  }
  for (const std::string& mat : materials) {
    const auto colon = mat.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("expected N:A_OVER_D, e.g. 3:0.4");
      PlateauSetting p;
      p.asperities = std::stoi(mat.substr(0, colon));
      p.a_over_d = std::stod(mat.substr(colon + 1));
      if (dim != 2) throw std::invalid_argument("asperity clusters are 2D only (system.dim = 2)");
      p.mu_eff = mu_eff(p.asperities, p.a_over_d);
      p.label = fmt::format("asp_n{}_ad{:g}", p.asperities, p.a_over_d);
      p.friction = "asperity";
      p.overrides = {"contact.friction=\"asperity\"", fmt::format("grain.asperities={}", p.asperities),
                     fmt::format("grain.a_over_d={:.17g}", p.a_over_d)};
      out.push_back(p);
    } catch (const std::exception& e) {
      errors.push_back(fmt::format("--materials {}: {}", mat, e.what()));
    }
  }
  return out;
}

void write_plateaus_csv(const std::filesystem::path& dir, const std::vector<PlateauSetting>& settings) {
  std::string csv = "group,friction,mu,asperities,a_over_d,mu_eff,re_star,theta_c,theta_lo,theta_hi,state,runs\n";
  for (const auto& row : read_csv_table(dir / "threshold.csv")) {
    auto cell = [&](const char* column) {
      const auto it = row.find(column);
      return it == row.end() ? std::string() : it->second;
    };
    for (const PlateauSetting& s : settings) {
      if (s.label != cell("group")) continue;
      const bool cs = s.friction == "cundall-strack";
      csv +=
          fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", s.label, s.friction, cs ? fmt::format("{:g}", s.mu) : "",
                      cs ? "" : std::to_string(s.asperities), cs ? "" : fmt::format("{:g}", s.a_over_d),
                      cs ? "" : fmt::format("{:.10g}", s.mu_eff), cell("re_star"), cell("theta_c"), cell("theta_lo"),
                      cell("theta_hi"), cell("state"), cell("runs"));
    }
  }
  write_file_atomic(dir / "plateaus.csv", csv);
}

}  // namespace sedonset
