#include "command.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <ostream>

#include "io/files.hpp"
#include "io/presets.hpp"

namespace sedonset {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

bool read_config_source(const std::string& arg, std::string& text, std::string& stem, std::ostream& err) {
  std::error_code ec;
  const auto status = std::filesystem::status(arg, ec);
  // Any readable file: a regular one, or a character device or pipe (/dev/null, <(…)).
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_directory(status)) {
    try {
      text = read_file(arg);
    } catch (const std::runtime_error& e) {
      err << fmt::format("sedonset: {}: {}\n", arg, e.what());
      return false;
    }
    stem = std::filesystem::path(arg).stem().string();
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      err << fmt::format(
          "sedonset: {}: the config file is empty (it needs at least [fluid] theta and re_star; `sedonset preset "
          "S-1-quick` prints a complete one)\n",
          arg);
      return false;
    }
    return true;
  }
  if (std::filesystem::is_directory(status)) {
    err << fmt::format("sedonset: {}: is a folder, not a config file\n", arg);
    return false;
  }
  if (const Preset* p = find_preset(arg)) {
    text = p->toml;
    stem = p->name;
    return true;
  }
  err << fmt::format("sedonset: {}: no such file, and not a preset (`sedonset preset --list` lists them)\n", arg);
  return false;
}

void print_errors(const std::string& source, const std::vector<std::string>& errors, std::ostream& err) {
  err << fmt::format("sedonset: {} error{} in {}:\n", errors.size(), errors.size() == 1 ? "" : "s", source);
  for (const auto& e : errors) err << "  " << e << "\n";
}

std::optional<RunPlan> load_plan(const std::string& source, const std::vector<std::string>& overrides,
                                 std::ostream& err, std::string* stem_out) {
  std::string text, stem;
  if (!read_config_source(source, text, stem, err)) return std::nullopt;
  PlanResult pr = plan_from_text(text, source, overrides);
  if (!pr.plan) {
    print_errors(source, pr.errors, err);
    return std::nullopt;
  }
  if (stem_out) *stem_out = stem;
  return std::move(pr.plan);
}

}  // namespace sedonset
