// The plateau study (MODEL.md §8): Θc at a low and a high Re* for each friction setting,
// Cundall–Strack μ and asperity materials μ_eff, run as the groups of one threshold
// study; plateaus.csv joins threshold.csv's rows with their settings.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sedonset {

/// One friction setting of the plateau study (MODEL.md §8): Cundall–Strack at μ, or an
/// asperity material (n, a/d).
struct PlateauSetting {
  std::string label, friction;
  double mu = 0.0;
  int asperities = 0;
  double a_over_d = 0.0, mu_eff = 0.0;
  std::vector<std::string> overrides;
};

/// The settings of `--mu` (study.mu) and `--materials` (study.materials, "n:a/d"); with
/// neither, the study's set (μ from 1e-4 to 5, and in 2D its 13 asperity materials). Bad
/// entries go to errors, each naming its value.
std::vector<PlateauSetting> plateau_settings(std::vector<double> mu, std::vector<std::string> materials, int dim,
                                             std::vector<std::string>& errors);

/// plateaus.csv in dir: threshold.csv's rows (read by column name) joined with their
/// friction settings by group label.
void write_plateaus_csv(const std::filesystem::path& dir, const std::vector<PlateauSetting>& settings);

}  // namespace sedonset
