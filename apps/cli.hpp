// The `sedonset` command line, as a function so tests can drive it in-process.
#pragma once

#include <iosfwd>

namespace sedonset {

/// Parses argv and runs the subcommand; returns the process exit code
/// (0 ok, 2 bad input, 3 numerical blow-up, 130 interrupted).
int cli_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace sedonset
