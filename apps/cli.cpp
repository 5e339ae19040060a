#include "cli.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <exception>
#include <ostream>
#include <vector>

#include "command.hpp"

namespace sedonset {

std::vector<Command> all_commands() {
  std::vector<Command> table = {run_command(),   params_command(), preset_command(),
                                bench_command(), config_command(), keys_command()};
  for (Command& c : study_commands()) table.push_back(std::move(c));
  for (Command c : {phi_layers_command(), mu_eff_command(), profiles_command(), weibull_command(), plot_command()})
    table.push_back(std::move(c));
  return table;
}

int cli_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  // A file over the size limit (ulimit -f) is a write error to report, not a signal that
  // kills the process with its tables half-written.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"sedonset: discrete-element simulations of the threshold of sediment motion"};
  app.require_subcommand(1);
  const std::vector<Command> table = all_commands();
  std::vector<CLI::App*> subs;
  for (const Command& c : table) {
    subs.push_back(app.add_subcommand(c.name, c.help));
    c.options(*subs.back());
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help
    err << "sedonset: " << e.what() << "\n";
    err << "run `sedonset --help` for usage\n";
    return 2;
  }

  try {
    for (std::size_t k = 0; k < table.size(); ++k)
      if (subs[k]->parsed()) return table[k].run(out, err);
  } catch (const std::exception& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
  return 2;
}

}  // namespace sedonset
