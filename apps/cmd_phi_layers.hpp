// `sedonset phi-layers`: see cmd_phi_layers.cpp.
#pragma once

#include <iosfwd>
#include <string>

namespace sedonset {

/// Exit code 0, or 2 with a message when RUN_DIR is not a readable run folder.
int cmd_phi_layers(const std::string& run_dir, double dz, std::ostream& out, std::ostream& err);

}  // namespace sedonset
