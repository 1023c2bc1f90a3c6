#include "cli_args.hpp"

namespace smcpc::cli {
namespace {

void add_config(CLI::App& cmd, Args& a) {
  cmd.add_option("CONFIG", a.config, "the scenario file (YAML)")->required()->type_name("FILE");
}
void add_set(CLI::App& cmd, Args& a) {
  cmd.add_option("--set", a.overrides, "override a scenario key (repeatable, in order)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->take_all();
}
void add_allow_unstable(CLI::App& cmd, Args& a) {
  cmd.add_flag("--allow-unstable", a.allow_unstable,
               "run even when the stability check says the closed loop diverges");
}
void add_out(CLI::App& cmd, Args& a, const char* what) {
  cmd.add_option_function<std::string>(
         "--out", [&a](const std::string& v) { a.out = v; }, what)
      ->type_name("DIR");
}

}  // namespace

Commands declare_commands(CLI::App& app, Args& a) {
  Commands c;
  c.simulate = app.add_subcommand(
      "simulate",
      "Runs the scenario in one process (in-process bus, lockstep; timing.clock and "
      "transport.vendor are ignored, and it says so) and writes DIR/trajectory.csv and "
      "DIR/summary.json.");
  add_config(*c.simulate, a);
  add_out(*c.simulate, a, "the output directory (refused before the run if it cannot be written)");
  c.simulate->get_option("--out")->required();
  add_set(*c.simulate, a);
  add_allow_unstable(*c.simulate, a);

  c.launch = app.add_subcommand(
      "launch",
      "Starts the processes the scenario implies (plant, sensor-gateway, one actuator gateway per "
      "devices.actuator_gateways entry or agent, one cloud-node per cloud, recorder) over DDS, "
      "waits for them to finish and writes DIR/trajectory.csv and DIR/summary.json (as simulate), "
      "DIR/logs/<process>.log and DIR/stats/. Stops everything on SIGINT/SIGTERM (children get "
      "SIGTERM, SIGKILL after launch.grace_period).");
  add_config(*c.launch, a);
  add_out(*c.launch, a, "the output directory (default out/<scenario name>)");
  c.launch
      ->add_option_function<std::string>(
          "--vendor", [&a](const std::string& v) { a.vendor = v; },
          "fastdds or cyclonedds: --set transport.vendor=V (launch.vendors still applies per "
          "process; SMCPC_DDS_VENDOR overrides everything)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}))
      ->type_name("V");
  c.launch
      ->add_option_function<std::string>(
          "--host", [&a](const std::string& v) { a.host = v; },
          "start only the processes hosts: places on H (default localhost)")
      ->type_name("H");
  c.launch
      ->add_option_function<double>(
          "--clock-skew", [&a](double v) { a.clock_skew = v; },
          "pass --clock-skew S to every process started: they act as on a host whose wall clock "
          "is S seconds ahead (negative: behind), to rehearse unsynchronised clocks")
      ->check(CLI::Range(-3600.0, 3600.0))
      ->type_name("S");
  add_set(*c.launch, a);
  add_allow_unstable(*c.launch, a);

  c.explain = app.add_subcommand(
      "explain",
      "Shows the resolved delays, horizons, observer gain, switching band and the stability "
      "verdict of the whole networked loop.");
  add_config(*c.explain, a);
  add_set(*c.explain, a);
  c.explain->add_flag("--json", a.json, "print JSON instead of text");
  c.explain->add_flag("--matrices", a.matrices, "include the stacked predictor matrices");

  c.schema = app.add_subcommand(
      "schema",
      "Prints every scenario key with its type, unit, default and range: the table of "
      "docs/configuration.md, or JSON.");
  c.schema->add_flag("--json", a.json, "print JSON instead of the Markdown table");

  c.security = app.add_subcommand(
      "security",
      "DDS Security for a scenario's processes (docs/security.md): smcpc security init.");
  c.security->require_subcommand(1);
  c.security_init = c.security->add_subcommand(
      "init",
      "Makes, with OpenSSL, what transport.security needs for every process of the scenario: a "
      "CA, a certificate and key per process, the governance document (authentication, access "
      "control and encryption on) and per process a signed permissions document that allows "
      "exactly the topics and partitions it uses.");
  add_config(*c.security_init, a);
  add_out(*c.security_init, a,
          "the directory to write (created; refused if it holds a CA already)");
  c.security_init->get_option("--out")->required();
  add_set(*c.security_init, a);

  c.help = app.add_subcommand("help", "Prints this help, or a command's: smcpc help COMMAND.");
  c.help->allow_extras();

  for (CLI::App* cmd : {c.simulate, c.launch, c.explain, c.schema, c.security_init}) {
    service::add_common_options(*cmd, a.log);
  }
  return c;
}

}  // namespace smcpc::cli
