#include "study/plots.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <ostream>

#include "io/files.hpp"

#ifndef SEDONSET_BUILD_PYTHON
#define SEDONSET_BUILD_PYTHON ""
#endif

namespace sedonset {

extern const EmbeddedFile kPlotPackage[];  // python/sedonset_plots/*.py, embedded at build time

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string find_plot_python() {
  const char* env = std::getenv("SEDONSET_PYTHON");
  for (const std::string& py : {std::string(env ? env : ""), std::string(SEDONSET_BUILD_PYTHON),
                                std::string("/usr/bin/python3"), std::string("python3")}) {
    if (py.empty()) continue;
    const std::string cmd = shell_quote(py) + " -c 'import matplotlib, numpy' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

bool draw_plot(const std::string& kind, const std::filesystem::path& dir, const std::string& extra, std::ostream& log) {
  const std::string py = find_plot_python();
  if (py.empty()) {
    log << fmt::format(
        "sedonset: no {}.png: no python3 here imports matplotlib and numpy (Debian: apt-get install "
        "python3-matplotlib python3-numpy, or set SEDONSET_PYTHON); the CSV files are complete, and "
        "`sedonset plot {} {}` draws it later\n",
        kind == "shields" ? "shields" : kind, kind, dir.string());
    return false;
  }
  // One folder per process and call: threads of one study may draw at once.
  static std::atomic<int> calls{0};
  const std::filesystem::path root = std::filesystem::temp_directory_path() /
                                     fmt::format("sedonset_plots_{}_{}", static_cast<long>(getpid()), calls++);
  std::filesystem::create_directories(root / "sedonset_plots");
  for (const EmbeddedFile* f = kPlotPackage; f->name != nullptr; ++f)
    write_file_atomic(root / "sedonset_plots" / f->name, f->text);
  const std::string cmd =
      fmt::format("PYTHONPATH={}\"${{PYTHONPATH:+:$PYTHONPATH}}\" {} -m sedonset_plots {} {} {}",
                  shell_quote(root.string()), shell_quote(py), kind, shell_quote(dir.string()), extra);
  const int rc = std::system(cmd.c_str());
  std::error_code ignored;
  std::filesystem::remove_all(root, ignored);
  if (rc != 0) {
    log << fmt::format("sedonset: plotting failed ({} exited with {}): {}\n", py, rc, cmd);
    return false;
  }
  return true;
}

}  // namespace sedonset
