// `sedonset keys`: the configuration reference in Markdown (docs/CONFIG.md is made from it).
#include <ostream>

#include "command.hpp"
#include "io/config.hpp"

namespace sedonset {

Command keys_command() {
  return {"keys", "print the configuration reference (Markdown)", [](CLI::App&) {},
          [](std::ostream& out, std::ostream&) {
            out << schema_markdown();
            return 0;
          }};
}

}  // namespace sedonset
