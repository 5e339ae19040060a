// The study plots, drawn by the package python/sedonset_plots/ (compiled into the binary) with an
// interpreter that imports matplotlib and numpy: $SEDONSET_PYTHON, then the one CMake
// found, then /usr/bin/python3 (where Debian's python3-* packages live), then python3.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>

namespace sedonset {

/// s in single quotes for /bin/sh (a ' inside becomes '\'').
std::string shell_quote(const std::string& s);

/// The interpreter, or "" if none imports matplotlib and numpy.
std::string find_plot_python();

/// One file of the embedded plot package: its name and its text.
struct EmbeddedFile {
  const char* name;
  const char* text;
};

/// Writes the plot package into a fresh temporary folder, runs
/// `python3 -m sedonset_plots kind dir [extra]` from it and removes the folder; on failure
/// says why on `log` and returns false.
bool draw_plot(const std::string& kind, const std::filesystem::path& dir, const std::string& extra, std::ostream& log);

}  // namespace sedonset
