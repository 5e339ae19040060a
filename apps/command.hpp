// The `sedonset` subcommands as data: each is a name, its one-line help, the options it
// adds to its CLI11 subcommand (bound to arguments the command owns) and what it runs
// once parsed. cli.cpp builds the command line from the table and dispatches, nothing
// more. Each command lives in its own file, apps/cmd_NAME.cpp; the six studies share one
// (cmd_study.cpp), since they are one command over a StudyKind (src/study/study_setup).
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "io/run_plan.hpp"

namespace sedonset {

struct Command {
  std::string name;
  std::string help;
  std::function<void(CLI::App&)> options;                        ///< adds the command's options
  std::function<int(std::ostream& out, std::ostream& err)> run;  ///< the exit code
};

// One run and its configuration.
Command run_command();     ///< cmd_run.cpp
Command params_command();  ///< cmd_params.cpp
Command preset_command();  ///< cmd_preset.cpp
Command bench_command();   ///< cmd_bench.cpp
Command config_command();  ///< cmd_config.cpp
Command keys_command();    ///< cmd_keys.cpp
/// threshold, plateaus, sweep, lift, hysteresis, onset (cmd_study.cpp).
std::vector<Command> study_commands();
// Analyses and plots of finished folders.
Command phi_layers_command();  ///< cmd_phi_layers.cpp
Command mu_eff_command();      ///< cmd_mu_eff.cpp
Command profiles_command();    ///< cmd_profiles.cpp
Command weibull_command();     ///< cmd_weibull.cpp
Command plot_command();        ///< cmd_plot.cpp

/// Every command, in the order `sedonset --help` lists them.
std::vector<Command> all_commands();

// Shared by the commands (command.cpp).

/// Set by SIGINT/SIGTERM while a run or study is going (on_interrupt); runs stop at
/// their next check and every finished file is kept.
extern std::atomic<bool> g_interrupted;
extern "C" void on_interrupt(int);

/// on_interrupt for SIGINT and SIGTERM (a cluster's time limit) while it lives, the
/// previous handlers restored on every path out; g_interrupted starts false.
struct InterruptScope {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  InterruptScope() : old_int(std::signal(SIGINT, on_interrupt)), old_term(std::signal(SIGTERM, on_interrupt)) {
    g_interrupted.store(false);
  }
  ~InterruptScope() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

/// A config argument is a file, or the name of a built-in preset; false (with the
/// message written to err) when it is neither, is empty or cannot be read.
bool read_config_source(const std::string& arg, std::string& text, std::string& stem, std::ostream& err);
void print_errors(const std::string& source, const std::vector<std::string>& errors, std::ostream& err);
/// Reads a config file or preset, applies overrides, validates and plans; prints every
/// error and returns nothing when the input is bad.
std::optional<RunPlan> load_plan(const std::string& source, const std::vector<std::string>& overrides,
                                 std::ostream& err, std::string* stem_out = nullptr);

}  // namespace sedonset
