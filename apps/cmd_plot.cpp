// `sedonset plot`: redraw a study's figure from its CSV files (python/sedonset_plots/).
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "study/plots.hpp"

namespace sedonset {

namespace {

struct PlotArgs {
  std::string kind, dir, convention = "study";
  std::vector<std::string> compare;
};

}  // namespace

Command plot_command() {
  auto pa = std::make_shared<PlotArgs>();
  return {"plot", "redraw a study's plot from its CSV files",
          [pa](CLI::App& c) {
            c.add_option(
                 "kind", pa->kind,
                 "shields, hazard (Θc at observation times), sweep, plateaus, weibull, lift, hysteresis, profiles (a "
                 "study folder), bed (a "
                 "final.xyz) or movie (a run folder with trajectory.xyz: movie.mp4 with ffmpeg, else movie.gif, "
                 "and movie-strip.png)")
                ->required()
                ->check(CLI::IsMember({"shields", "hazard", "sweep", "bed", "plateaus", "weibull", "lift", "hysteresis",
                                       "profiles", "movie"}));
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
            if (pa->kind == "bed") extra = shell_quote((std::filesystem::path(pa->dir).parent_path() / "bed").string());
            return draw_plot(pa->kind, pa->dir, extra, err) ? 0 : 1;
          }};
}

}  // namespace sedonset
