// smcpc: the command-line interface (simulate, launch, explain, schema, security).

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>

#include "cli_args.hpp"
#include "command_line.hpp"
#include "commands.hpp"

namespace {

using namespace smcpc;

// `smcpc help [COMMAND]`.
int print_help(const CLI::App& app, const CLI::App& help) {
  // app.help() would describe the `help` subcommand that was parsed: ask
  // the formatter for the top level itself.
  const std::string top = app.get_formatter()->make_help(&app, "smcpc", CLI::AppFormatMode::Normal);
  const auto extras = help.remaining();
  if (extras.empty()) {
    std::cout << top;
    return service::kExitOk;
  }
  for (const CLI::App* cmd : app.get_subcommands({})) {
    if (cmd->get_name() == extras.front() && extras.size() == 1) {
      std::cout << cmd->help("smcpc");
      return service::kExitOk;
    }
  }
  std::cerr << "smcpc help: no command '" << extras.front() << "'\n" << top;
  return service::kExitUsage;
}

int run(int argc, char** argv) {
  CLI::App app(
      "smcpc: distributed sliding-mode cloud predictive control of a formation of "
      "air-bearing spacecraft simulators, over DDS.",
      "smcpc");
  app.set_version_flag("--version", std::string("smcpc ") + service::version());
  app.footer(service::exit_code_help());
  app.require_subcommand(1);
  cli::Args args;
  const cli::Commands cmd = cli::declare_commands(app, args);
  const auto commands = app.get_subcommands({});
  const bool known =
      argc > 1 && std::any_of(commands.begin(), commands.end(),
                              [&](const CLI::App* c) { return c->get_name() == argv[1]; });
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::cerr << "smcpc: unknown command '" << argv[1]
              << "' (commands: simulate, launch, explain, schema, security, help)\n";
    return service::kExitUsage;
  }
  if (const int code = service::parse_command_line(app, argc, argv); code >= 0) return code;
  if (cmd.help->parsed()) return print_help(app, *cmd.help);
  service::apply_log_options(args.log, "smcpc");
  if (cmd.simulate->parsed()) return cli::run_simulate(args);
  if (cmd.explain->parsed()) return cli::run_explain(args);
  if (cmd.launch->parsed()) return cli::run_launch(args);
  if (cmd.schema->parsed()) return cli::run_schema(args.json);
  if (cmd.security_init->parsed()) return cli::run_security_init(args);
  return service::kExitUsage;  // require_subcommand(1) makes this unreachable
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "smcpc: error: " << e.what() << '\n';
  } catch (...) {
    std::cerr << "smcpc: error: an exception that is not a std::exception\n";
  }
  return service::kExitFailed;
}
