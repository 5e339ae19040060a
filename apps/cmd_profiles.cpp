// `sedonset profiles`: bed profiles at Θ ≈ Θc of a finished threshold study (docs/STUDIES.md).
#include <memory>
#include <ostream>
#include <string>

#include "command.hpp"
#include "study/comparison_studies.hpp"

namespace sedonset {

namespace {

struct ProfilesArgs {
  std::string dir, out;
  bool no_plot = false;
};

}  // namespace

Command profiles_command() {
  auto pr = std::make_shared<ProfilesArgs>();
  return {"profiles", "bed profiles at Θ ≈ Θc from a finished threshold study: φ, v_x, a_x and mobile-layer figures",
          [pr](CLI::App& c) {
            c.add_option("dir", pr->dir, "the threshold study folder")->required()->check(CLI::ExistingDirectory);
            c.add_option("--out", pr->out, "folder for the outputs (default: the study folder)");
            c.add_flag("--no-plot", pr->no_plot, "write the CSV files only");
          },
          [pr](std::ostream& out, std::ostream& err) {
            return write_profiles(pr->dir, pr->out.empty() ? pr->dir : pr->out, !pr->no_plot, out, err) ? 0 : 1;
          }};
}

}  // namespace sedonset
