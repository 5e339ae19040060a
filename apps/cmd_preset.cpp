// `sedonset preset`: print a built-in preset's TOML, or list them (presets/).
#include <fmt/format.h>

#include <memory>
#include <ostream>
#include <utility>

#include "command.hpp"
#include "io/presets.hpp"

namespace sedonset {

Command preset_command() {
  auto preset = std::make_shared<std::pair<std::string, bool>>();  // name, --list
  return {"preset", "print a preset's TOML, or list the presets",
          [preset](CLI::App& c) {
            c.add_option("name", preset->first, "preset name");
            c.add_flag("--list", preset->second, "list the presets");
          },
          [preset](std::ostream& out, std::ostream& err) {
            if (preset->second || preset->first.empty()) {
              for (const Preset& p : presets()) out << p.name << "\n";
              return 0;
            }
            if (const Preset* p = find_preset(preset->first)) {
              out << p->toml;
              return 0;
            }
            err << fmt::format("sedonset: no preset named {} (`sedonset preset --list` lists them)\n", preset->first);
            return 2;
          }};
}

}  // namespace sedonset
