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
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <set>
#include <streambuf>

#include "child_spec.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "device_keys.hpp"
#include "lan.hpp"
#include "launch_plan.hpp"
#include "load_scenario.hpp"
#include "other_runs.hpp"
#include "run_outputs.hpp"
#include "secure_files.hpp"
#include "shm_leftovers.hpp"
#include "smcpc/runtime/topology.hpp"
#include "smcpc/transport/factory.hpp"
#include "stop_signal.hpp"
#include "supervisor.hpp"

namespace smcpc::cli {
namespace {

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

// Every process needs a DDS vendor this build has; the in-process bus
// cannot span processes.
bool vendors_usable(const config::Scenario& scenario, const runtime::Topology& topology) {
  const auto vendors = transport::available_vendors();
  for (const auto& p : topology.processes) {
    const std::string v = transport::resolve_vendor(p.vendor);
    if (v == "inprocess" || std::find(vendors.begin(), vendors.end(), v) == vendors.end()) {
      std::cerr << "smcpc launch: " << p.id << " would use the vendor '" << v << "': "
                << (v == "inprocess" ? "separate processes cannot share the in-process bus; "
                                     : "this build does not have it; ")
                << "set transport.vendor (or --vendor, or launch.vendors." << p.name << ") in "
                << scenario.source << " to fastdds or cyclonedds\n";
      return false;
    }
  }
  return true;
}

// The output directory, emptied of an earlier run's results (they must not
// pass for this one's).
bool prepare_out(const std::filesystem::path& out) {
  if (const auto why = service::unwritable_reason(out / "stats")) {
    std::cerr << "smcpc launch: --out: " << *why << '\n';
    return false;
  }
  std::error_code ec;
  for (const char* f : {"trajectory.csv", "summary.json"}) std::filesystem::remove(out / f, ec);
  std::filesystem::remove_all(out / "logs", ec);
  return true;
}

void log_events(spdlog::logger& log, const std::vector<launch::Event>& events) {
  for (const auto& e : events) {
    const bool bad = (e.kind == launch::Event::exited && e.exit_code != 0) ||
                     e.kind == launch::Event::killed || e.kind == launch::Event::gave_up;
    if (bad) {
      log.warn("{}", launch::to_string(e));
    } else {
      log.info("{}", launch::to_string(e));
    }
  }
}

std::string failure_of(const launch::ChildStatus& s) {
  return s.name + " failed (" +
         (s.signal ? "killed by signal " + std::to_string(*s.signal)
                   : "exit code " + std::to_string(s.exit_code.value_or(-1))) +
         (s.restarts > 0 ? ", after " + std::to_string(s.restarts) + " restart(s)" : "") +
         "; see " + s.log_file.string() + ")";
}

// Watches the children until they have all exited, one has failed, a stop
// signal came, or the grace period after the recorder had every step is
// over. Returns what went wrong, empty if nothing.
std::string supervise(launch::Supervisor& supervisor, std::chrono::milliseconds grace,
                      spdlog::logger& log) {
  std::optional<std::chrono::steady_clock::time_point> recorder_done;
  for (;;) {
    log_events(log, supervisor.poll(std::chrono::milliseconds(100)));
    if (service::stop_requested()) {
      return "stopped by signal " + std::to_string(service::stop_signal());
    }
    for (const auto& s : supervisor.statuses()) {
      if (s.state == launch::ChildState::failed) return failure_of(s);
      if (s.name == "recorder" && s.state == launch::ChildState::exited && !recorder_done) {
        recorder_done = std::chrono::steady_clock::now();
      }
    }
    if (supervisor.all_exited()) return {};
    if (recorder_done && std::chrono::steady_clock::now() - *recorder_done > grace) {
      for (const auto& s : supervisor.statuses()) {
        if (s.state == launch::ChildState::running) {
          return s.name + " was still running " + std::to_string(grace.count()) +
                 " ms after the recorder had every step";
        }
      }
      return {};
    }
  }
}

// After stop_all(): a child that did not exit cleanly, or Fast DDS
// shared-memory files this run left behind. Empty if neither.
std::string check_ending(const launch::Supervisor& supervisor,
                         const std::vector<std::string>& shm_before, spdlog::logger& log) {
  std::string failure;
  for (const auto& s : supervisor.statuses()) {
    if (s.restarts > 0) log.info("{} was restarted {} time(s)", s.name, s.restarts);
    if (failure.empty() &&
        (s.state != launch::ChildState::exited || s.exit_code.value_or(1) != 0)) {
      failure = s.name + " did not exit cleanly (" + launch::to_string(s.state) + ")";
    }
  }
  std::vector<std::string> leftovers;
  for (const auto& f : launch::fastdds_shm_leftovers()) {
    if (std::find(shm_before.begin(), shm_before.end(), f) == shm_before.end()) {
      leftovers.push_back(f);
    }
  }
  if (!leftovers.empty()) {
    log.warn("{} Fast DDS shared-memory file(s) appeared during the run, e.g. {}", leftovers.size(),
             leftovers.front());
    if (failure.empty()) failure = "Fast DDS shared-memory files were left in /dev/shm";
  }
  return failure;
}

// transport.run_id, or one made for this launch (launch_plan.hpp): when
// processes run on other hosts too, from the scenario file's bytes, so that
// every host's launcher agrees.
std::string run_id_of(const config::Scenario& scenario, bool several_hosts) {
  std::string bytes;
  if (several_hosts) {
    std::ifstream in(scenario.source, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::random_device random;
  const std::uint64_t nonce = (static_cast<std::uint64_t>(random()) << 32U) ^ random();
  return launch::run_id(scenario, several_hosts, bytes, nonce);
}

// Says which other runs are live on this DDS domain; this one goes on, apart
// from them (its processes read only its own partitions).
void name_other_runs(const config::Scenario& scenario, const std::string& vendor,
                     const std::string& run, spdlog::logger& log) {
  const auto how_long =
      std::chrono::milliseconds(static_cast<long>(scenario.launch.look_for_runs * 1000.0));
  LiveRuns others;
  try {
    others = find_other_runs(scenario, vendor, run, how_long);
  } catch (const std::exception& e) {
    log.warn("could not look for other runs on DDS domain {}: {}", scenario.transport.domain_id,
             e.what());
    return;
  }
  for (const auto& [id, processes] : others) {
    std::string names;
    for (const auto& p : processes) names += (names.empty() ? "" : ", ") + p;
    log.warn(
        "another run is live on DDS domain {}: run {} ({} process(es): {}); run {} stays apart "
        "from it (each run reads only its own DDS partitions)",
        scenario.transport.domain_id, id.empty() ? "(without a run id)" : id, processes.size(),
        names, run);
  }
}

// The device keys and this host's processes' DDS Security files, read and
// checked before anything starts (each process reads them again).
bool secrets_usable(const config::Scenario& scenario,
                    const std::vector<const runtime::ProcessPlan*>& here, const std::string& run,
                    spdlog::logger& log) {
  try {
    if (service::device_keys(scenario).empty()) {
      log.info(
          "the device links are not authenticated (no devices.keys): anything that reaches their "
          "UDP ports can send valve and pose frames");
    }
    for (const auto* p : here) {
      auto options = service::dds_options(scenario);
      options.run = run;
      service::apply_security(scenario, p->id, options);
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "smcpc launch: " << e.what() << '\n';
    return false;
  }
  return true;
}

}  // namespace

int run_launch(Args args) {
  // --vendor was checked against fastdds and cyclonedds by the parser.
  if (args.vendor) args.overrides.push_back("transport.vendor=" + *args.vendor);
  const auto scenario = load_or_report(args);
  if (!scenario) return service::kExitUsage;
  auto log = spdlog::default_logger()->clone("launch");
  if (!stable_or_allowed(*scenario, args.allow_unstable, "launch", *log)) {
    return service::kExitFailed;
  }
  const auto topology = runtime::plan_topology(*scenario);
  if (!vendors_usable(*scenario, topology)) return service::kExitUsage;
  try {
    (void)service::resolve_lan(*scenario);  // transport.network: lan on this host
  } catch (const std::invalid_argument& e) {
    std::cerr << "smcpc launch: " << e.what() << '\n';
    return service::kExitUsage;
  }
  const std::string host = args.host.value_or("localhost");
  const auto share = launch::processes_on(topology, host);
  if (share.here.empty()) {
    std::cerr << "smcpc launch: no process of " << scenario->source << " is placed on host '"
              << host << "' (hosts:)\n";
    return service::kExitUsage;
  }
  // The run's identity on the domain, passed to every child.
  auto overrides = args.overrides;
  const std::string run = run_id_of(*scenario, !share.elsewhere.empty());
  if (scenario->transport.run_id.empty()) overrides.push_back("transport.run_id=" + run);
  if (!secrets_usable(*scenario, share.here, run, *log)) return service::kExitUsage;
  const launch::LaunchRequest request{own_directory(), scenario->source, overrides,
                                      args.out ? *args.out : "out/" + scenario->name,
                                      args.clock_skew};
  if (!prepare_out(request.out)) return service::kExitFailed;
  if (scenario->launch.look_for_runs > 0.0) {
    name_other_runs(*scenario, transport::resolve_vendor(share.here.front()->vendor), run, *log);
  }

  const auto shm_before = launch::fastdds_shm_leftovers();
  ConsoleFilter filter;
  std::ostream console(&filter);
  service::install_stop_handlers();
  launch::Supervisor supervisor(request.out / "logs", &console);
  launch::StopGuard guard(supervisor);
  const double t0 = unix_now();
  for (const auto* p : share.here) supervisor.start(launch::child_spec(*scenario, *p, request));
  log->info("started {} processes of '{}' (run {}) at unix={:.6f} (host {}, logs in {})",
            share.here.size(), scenario->name, run, t0, host, (request.out / "logs").string());
  for (const auto& e : share.elsewhere) log->info("not started here: {}", e);

  const auto grace =
      std::chrono::milliseconds(static_cast<long>(scenario->launch.grace_period * 1000.0));
  std::string failure = supervise(supervisor, grace, *log);
  log_events(*log, supervisor.stop_all(grace));
  const std::string ending = check_ending(supervisor, shm_before, *log);
  if (failure.empty()) failure = ending;
  if (!failure.empty()) {
    std::cerr << "smcpc launch: the run failed: " << failure << '\n';
    return service::kExitFailed;
  }
  int restarts = 0;
  for (const auto& s : supervisor.statuses()) restarts += s.restarts;
  log->info("the run completed in {:.2f} s{}: every process exited cleanly; results in {}",
            unix_now() - t0,
            restarts > 0 ? fmt::format(" with {} restart(s)", restarts) : std::string(),
            request.out.string());
  return service::kExitOk;
}

}  // namespace smcpc::cli
