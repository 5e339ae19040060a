// `sedonset weibull`: the weakest-link analysis of finished onset studies (docs/STUDIES.md).
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "study/onset_study.hpp"

namespace sedonset {

namespace {

struct WeibullArgs {
  std::vector<std::string> dirs;
  std::string out;
  double theta_c = -1.0;
  int bootstrap = 200;
  bool no_plot = false;
};

}  // namespace

Command weibull_command() {
  auto wa = std::make_shared<WeibullArgs>();
  return {"weibull", "weakest-link analysis of finished onset studies: Weibull fit, collapse, size scaling, t_m",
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
          }};
}

}  // namespace sedonset
