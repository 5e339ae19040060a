#include "cli.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <exception>
#include <ostream>
#include <vector>

#include "command.hpp"

namespace sedonset {

int cli_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  // A file over the size limit (ulimit -f) is a write error to report, not a signal that
  // kills the process with its tables half-written.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"sedonset: discrete-element simulations of the threshold of sediment motion"};
  app.require_subcommand(1);
  std::vector<Command> table = run_commands();
  for (auto* more : {study_commands, analysis_commands})
    for (Command& c : more()) table.push_back(std::move(c));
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
