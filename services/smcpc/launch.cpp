// smcpc launch: the scenario as a distributed system on this machine (or the
// part of it placed on --host H): the plant, the sensor gateway, the
// actuator gateways, one cloud-node daemon per cloud and the recorder, each
// a separate process talking DDS (and UDP between the gateways and the
// plant), started, watched and stopped by a supervisor (services/launch).

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <set>
#include <streambuf>

#include "child_spec.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "load_scenario.hpp"
#include "shm_leftovers.hpp"
#include "smcpc/runtime/topology.hpp"
#include "smcpc/transport/factory.hpp"
#include "stop_signal.hpp"
#include "supervisor.hpp"

namespace smcpc::cli {
namespace {

constexpr const char* kUsage =
    "usage: smcpc launch CONFIG [--out DIR] [--vendor V] [--set key=value]... [--host H]\n"
    "                    [--allow-unstable]\n\n"
    "Starts the processes the scenario implies (plant, sensor-gateway, one actuator\n"
    "gateway per devices.actuator_gateways entry or agent, one cloud-node per cloud,\n"
    "recorder) over DDS, waits for them to finish and writes DIR/trajectory.csv and\n"
    "DIR/summary.json (as `smcpc simulate`), DIR/logs/<process>.log and DIR/stats/.\n"
    "  --out DIR    default out/<scenario name>\n"
    "  --vendor V   fastdds or cyclonedds: --set transport.vendor=V (launch.vendors still\n"
    "               applies per process; SMCPC_DDS_VENDOR overrides everything)\n"
    "  --host H     start only the processes hosts: places on H (default localhost)\n"
    "Stops everything on SIGINT/SIGTERM (children get SIGTERM, SIGKILL after\n"
    "launch.grace_period).\n\n"
    "exit codes: 0 the run completed and every process exited cleanly, 1 the run failed\n"
    "or was stopped (the reason is printed), 2 usage or configuration error\n";

// The console copy of the children's output: everything the recorder says
// (progress lines, the summary table) and every warning or error of the
// others; the full logs are in DIR/logs/.
class ConsoleFilter : public std::streambuf {
 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return 0;
    if (c != '\n') {
      line_.push_back(static_cast<char>(c));
      return c;
    }
    if (line_.rfind("[recorder] ", 0) == 0 || line_.find("[warning]") != std::string::npos ||
        line_.find("[error]") != std::string::npos ||
        line_.find("[critical]") != std::string::npos ||
        line_.find("error:") != std::string::npos) {
      std::cout << line_ << std::endl;
    }
    line_.clear();
    return c;
  }

 private:
  std::string line_;
};

std::filesystem::path own_directory() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : self.parent_path();
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

launch::RestartPolicy restart_policy(const config::Scenario& s, runtime::ProcessKind kind) {
  launch::RestartPolicy p;
  const auto it = s.launch.restart.find(runtime::process_kind_name(kind));
  if (it == s.launch.restart.end() || it->second.policy == config::RestartPolicy::never) return p;
  p.kind = launch::RestartPolicy::on_failure;
  p.max_restarts = it->second.retries;
  p.backoff_s = it->second.backoff;
  return p;
}

const char* program_of(runtime::ProcessKind kind) {
  switch (kind) {
    case runtime::ProcessKind::plant:
      return "smcpc-plant";
    case runtime::ProcessKind::sensor_gateway:
      return "smcpc-sensor-gateway";
    case runtime::ProcessKind::actuator_gateway:
      return "smcpc-actuator-gateway";
    case runtime::ProcessKind::cloud_node:
      return "smcpc-cloud-node";
    case runtime::ProcessKind::recorder:
      return "smcpc-recorder";
  }
  return "";
}

}  // namespace

int run_launch(int argc, char** argv) {
  Parsed parsed = parse_subcommand(argc, argv, "launch", kUsage,
                                   {"--set", "--out", "--vendor", "--host", "--allow-unstable"});
  if (parsed.exit_code >= 0) return parsed.exit_code;
  Args args = parsed.args;
  if (args.vendor) {
    if (*args.vendor != "fastdds" && *args.vendor != "cyclonedds") {
      std::cerr << "smcpc launch: --vendor takes fastdds or cyclonedds, not '" << *args.vendor
                << "'\n"
                << kUsage;
      return 2;
    }
    args.overrides.push_back("transport.vendor=" + *args.vendor);
  }
  const auto scenario = load_or_report(args);
  if (!scenario) return 2;
  auto log = spdlog::default_logger()->clone("launch");
  if (!stable_or_allowed(*scenario, args.allow_unstable, "launch", *log)) return 1;

  const auto topology = runtime::plan_topology(*scenario);
  const auto vendors = transport::available_vendors();
  for (const auto& p : topology.processes) {
    const std::string v = transport::resolve_vendor(p.vendor);
    if (v == "inprocess" || std::find(vendors.begin(), vendors.end(), v) == vendors.end()) {
      std::cerr << "smcpc launch: " << p.id << " would use the vendor '" << v << "': "
                << (v == "inprocess" ? "separate processes cannot share the in-process bus; "
                                     : "this build does not have it; ")
                << "set transport.vendor (or --vendor, or launch.vendors." << p.name << ") in "
                << scenario->source << " to fastdds or cyclonedds\n";
      return 2;
    }
  }
  const std::string host = args.host.value_or("localhost");
  std::vector<const runtime::ProcessPlan*> here;
  std::set<std::string> elsewhere;
  for (const auto& p : topology.processes) {
    if (p.host == host) {
      here.push_back(&p);
    } else {
      elsewhere.insert(p.id + " on " + p.host);
    }
  }
  if (here.empty()) {
    std::cerr << "smcpc launch: no process of " << scenario->source << " is placed on host '"
              << host << "' (hosts:)\n";
    return 2;
  }

  const std::filesystem::path out = args.out ? *args.out : "out/" + scenario->name;
  std::error_code ec;
  std::filesystem::create_directories(out / "stats", ec);
  if (ec) {
    std::cerr << "smcpc launch: cannot create '" << (out / "stats").string()
              << "': " << ec.message() << '\n';
    return 1;
  }
  // Results of an earlier run must not pass for this one's.
  for (const char* f : {"trajectory.csv", "summary.json"}) std::filesystem::remove(out / f, ec);
  std::filesystem::remove_all(out / "logs", ec);

  const auto shm_before = launch::fastdds_shm_leftovers();
  const auto bin = own_directory();
  const bool realtime = scenario->timing.clock == config::Clock::realtime;
  ConsoleFilter filter;
  std::ostream console(&filter);
  service::install_stop_handlers();
  launch::Supervisor supervisor(out / "logs", &console);
  launch::StopGuard guard(supervisor);
  const double t0 = unix_now();
  for (const auto* p : here) {
    launch::ChildSpec spec;
    spec.name = p->id;
    spec.argv = {(bin / program_of(p->kind)).string(), "--config", scenario->source};
    for (const auto& o : args.overrides) {
      spec.argv.push_back("--set");
      spec.argv.push_back(o);
    }
    switch (p->kind) {
      case runtime::ProcessKind::cloud_node:
        spec.argv.insert(spec.argv.end(), {"--node", p->name});
        break;
      case runtime::ProcessKind::actuator_gateway:
        spec.argv.insert(spec.argv.end(), {"--gateway", p->name});
        break;
      case runtime::ProcessKind::recorder:
        spec.argv.insert(spec.argv.end(), {"--out", out.string()});
        break;
      default:
        break;
    }
    if (p->kind != runtime::ProcessKind::recorder) {
      spec.argv.insert(
          spec.argv.end(),
          {"--stats",
           (out / "stats" /
            std::filesystem::path(launch::log_file_name(p->id)).replace_extension(".json"))
               .string()});
    }
    // Realtime: every process waits for its peers, then the plant chooses
    // the epoch (step 0) and the others take it from its status
    // (RunMember::agree_epoch), so step 0 comes after everyone is ready
    // however long the start took, on every host alike.
    if (realtime) spec.argv.push_back("--await-peers");
    spec.restart = restart_policy(*scenario, p->kind);
    spec.stop_order = p->stop_order;
    supervisor.start(spec);
  }
  log->info("started {} processes of '{}' at unix={:.6f} (host {}, logs in {})", here.size(),
            scenario->name, t0, host, (out / "logs").string());
  for (const auto& e : elsewhere) log->info("not started here: {}", e);

  std::string failure;
  std::optional<std::chrono::steady_clock::time_point> recorder_done;
  const auto grace =
      std::chrono::milliseconds(static_cast<long>(scenario->launch.grace_period * 1000.0));
  auto note = [&](const std::vector<launch::Event>& events) {
    for (const auto& e : events) {
      const bool bad = (e.kind == launch::Event::exited && e.exit_code != 0) ||
                       e.kind == launch::Event::killed || e.kind == launch::Event::gave_up;
      if (bad) {
        log->warn("{}", launch::to_string(e));
      } else {
        log->info("{}", launch::to_string(e));
      }
    }
  };
  for (;;) {
    note(supervisor.poll(std::chrono::milliseconds(100)));
    if (service::stop_requested()) {
      failure = "stopped by signal " + std::to_string(service::stop_signal());
      break;
    }
    for (const auto& s : supervisor.statuses()) {
      if (s.state == launch::ChildState::failed && failure.empty()) {
        failure = s.name + " failed (" +
                  (s.signal ? "killed by signal " + std::to_string(*s.signal)
                            : "exit code " + std::to_string(s.exit_code.value_or(-1))) +
                  (s.restarts > 0 ? ", after " + std::to_string(s.restarts) + " restart(s)" : "") +
                  "; see " + s.log_file.string() + ")";
      }
      if (s.name == "recorder" && s.state == launch::ChildState::exited && !recorder_done) {
        recorder_done = std::chrono::steady_clock::now();
      }
    }
    if (!failure.empty() || supervisor.all_exited()) break;
    if (recorder_done && std::chrono::steady_clock::now() - *recorder_done > grace) {
      for (const auto& s : supervisor.statuses()) {
        if (s.state == launch::ChildState::running && failure.empty()) {
          failure = s.name + " was still running " + std::to_string(grace.count()) +
                    " ms after the recorder had every step";
        }
      }
      break;
    }
  }
  note(supervisor.stop_all(grace));
  int restarts = 0;
  for (const auto& s : supervisor.statuses()) {
    restarts += s.restarts;
    if (s.restarts > 0) log->info("{} was restarted {} time(s)", s.name, s.restarts);
    if (failure.empty() &&
        (s.state != launch::ChildState::exited || s.exit_code.value_or(1) != 0)) {
      failure = s.name + " did not exit cleanly (" + launch::to_string(s.state) + ")";
    }
  }
  const auto shm_after = launch::fastdds_shm_leftovers();
  std::vector<std::string> leftovers;
  for (const auto& f : shm_after) {
    if (std::find(shm_before.begin(), shm_before.end(), f) == shm_before.end()) {
      leftovers.push_back(f);
    }
  }
  if (!leftovers.empty()) {
    log->warn("{} Fast DDS shared-memory file(s) appeared during the run, e.g. {}",
              leftovers.size(), leftovers.front());
    if (failure.empty()) failure = "Fast DDS shared-memory files were left in /dev/shm";
  }
  if (!failure.empty()) {
    std::cerr << "smcpc launch: the run failed: " << failure << '\n';
    return 1;
  }
  log->info("the run completed in {:.2f} s{}: every process exited cleanly; results in {}",
            unix_now() - t0,
            restarts > 0 ? fmt::format(" with {} restart(s)", restarts) : std::string(),
            out.string());
  return 0;
}

}  // namespace smcpc::cli
