#include "launch_plan.hpp"

#include <cctype>
#include <cstdio>

namespace smcpc::launch {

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

RestartPolicy restart_policy(const config::Scenario& s, runtime::ProcessKind kind) {
  RestartPolicy p;
  const auto it = s.launch.restart.find(runtime::process_kind_name(kind));
  if (it == s.launch.restart.end() || it->second.policy == config::RestartPolicy::never) return p;
  p.kind = RestartPolicy::on_failure;
  p.max_restarts = it->second.retries;
  p.backoff_s = it->second.backoff;
  return p;
}

HostShare processes_on(const runtime::Topology& topology, const std::string& host) {
  HostShare share;
  for (const auto& p : topology.processes) {
    if (p.host == host) {
      share.here.push_back(&p);
    } else {
      share.elsewhere.push_back(p.id + " on " + p.host);
    }
  }
  return share;
}

std::string run_id(const config::Scenario& scenario, bool several_hosts,
                   std::string_view file_bytes, std::uint64_t nonce) {
  if (!scenario.transport.run_id.empty()) return scenario.transport.run_id;
  std::string id;
  for (char c : scenario.name) {
    if (id.size() == 40) break;
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_';
    id.push_back(keep ? c : '-');
  }
  if (id.empty()) id = "run";
  std::uint64_t tag = nonce;
  if (several_hosts) {
    tag = 14695981039346656037ULL;  // FNV-1a, 64 bits
    for (char c : file_bytes) {
      tag ^= static_cast<unsigned char>(c);
      tag *= 1099511628211ULL;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(tag));
  return id + "-" + hex;
}

ChildSpec child_spec(const config::Scenario& scenario, const runtime::ProcessPlan& p,
                     const LaunchRequest& request) {
  ChildSpec spec;
  spec.name = p.id;
  spec.argv = {(request.bin_dir / program_of(p.kind)).string(), "--config", request.config};
  for (const auto& o : request.overrides) {
    spec.argv.push_back("--set");
    spec.argv.push_back(o);
  }
  switch (p.kind) {
    case runtime::ProcessKind::cloud_node:
      spec.argv.insert(spec.argv.end(), {"--node", p.name});
      break;
    case runtime::ProcessKind::actuator_gateway:
      spec.argv.insert(spec.argv.end(), {"--gateway", p.name});
      break;
    case runtime::ProcessKind::recorder:
      spec.argv.insert(spec.argv.end(), {"--out", request.out.string()});
      break;
    case runtime::ProcessKind::plant:
    case runtime::ProcessKind::sensor_gateway:
      break;
  }
  if (p.kind != runtime::ProcessKind::recorder) {
    const auto stats = request.out / "stats" /
                       std::filesystem::path(log_file_name(p.id)).replace_extension(".json");
    spec.argv.insert(spec.argv.end(), {"--stats", stats.string()});
  }
  if (scenario.timing.clock == config::Clock::realtime) spec.argv.push_back("--await-peers");
  if (request.clock_skew) {
    char skew[32];
    std::snprintf(skew, sizeof skew, "%.17g", *request.clock_skew);
    spec.argv.insert(spec.argv.end(), {"--clock-skew", skew});
  }
  spec.restart = restart_policy(scenario, p.kind);
  spec.stop_order = p.stop_order;
  return spec;
}

}  // namespace smcpc::launch
