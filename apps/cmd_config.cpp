// `sedonset config`: validate a config and print it resolved, without running.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "io/config.hpp"
#include "io/run_plan.hpp"

namespace sedonset {

namespace {
struct ConfigArgs {
  std::string config;
  std::vector<std::string> set;
};
}  // namespace

Command config_command() {
  auto ca = std::make_shared<ConfigArgs>();
  return {"config", "validate a config and print it resolved (defaults, derived values), without running",
          [ca](CLI::App& c) {
            c.add_option("config", ca->config, "TOML file or preset name")->required();
            c.add_option("--set", ca->set, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
          },
          [ca](std::ostream& out, std::ostream& err) {
            const std::optional<RunPlan> plan = load_plan(ca->config, ca->set, err);
            if (!plan) return 2;
            out << resolved_toml(*plan);
            return 0;
          }};
}

}  // namespace sedonset
