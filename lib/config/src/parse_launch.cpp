#include "parse_launch.hpp"

#include <string_view>

namespace smcpc::config::detail {
namespace {

constexpr std::string_view kLaunchKeys[] = {"vendors", "restart", "grace_period", "start_timeout",
                                            "wait_report"};
constexpr std::string_view kRestartKeys[] = {"policy", "retries", "backoff"};
constexpr std::string_view kPolicies[] = {"never", "on-failure"};
// A separate process cannot join the in-process bus.
constexpr std::string_view kProcessVendors[] = {"fastdds", "cyclonedds"};

std::vector<std::string_view> views(const std::vector<std::string>& names) {
  return {names.begin(), names.end()};
}

// `kind: never`, `kind: on-failure` or `kind: {policy: on-failure, retries: 3, backoff: 0.5}`.
void read_restart(Reader& r, const Cursor& at, RestartConfig& out) {
  if (at.node.IsScalar()) {
    if (const auto p = r.keyword(at, kPolicies)) {
      out.policy = *p == "never" ? RestartPolicy::never : RestartPolicy::on_failure;
    }
    return;
  }
  const std::optional<MapView> m = r.map(at, kRestartKeys);
  if (!m) return;
  if (const Cursor* c = m->require("policy")) {
    if (const auto p = r.keyword(*c, kPolicies)) {
      out.policy = *p == "never" ? RestartPolicy::never : RestartPolicy::on_failure;
    }
  }
  if (const Cursor* c = m->find("retries"))
    out.retries = r.integer(*c, 0, 1000).value_or(out.retries);
  if (const Cursor* c = m->find("backoff")) {
    out.backoff = r.number(*c, Sign::positive, "s").value_or(out.backoff);
  }
}

}  // namespace

std::vector<std::string> process_names(const Scenario& s) {
  std::vector<std::string> names;
  for (const auto& c : s.clouds) names.push_back(c.name);
  if (s.devices.actuator_gateways.empty()) {
    for (const auto& a : s.agents) names.push_back(a.name);
  } else {
    for (const auto& g : s.devices.actuator_gateways) names.push_back(g.name);
  }
  for (const char* fixed : {"plant", "sensor-gateway", "recorder"}) names.emplace_back(fixed);
  return names;
}

void read_launch_sections(Reader& r, const Cursor* hosts, const Cursor* launch,
                          ParsedScenario& out) {
  Scenario& s = out.scenario;
  const std::vector<std::string> names = process_names(s);
  const std::vector<std::string_view> keys = views(names);
  if (hosts) {
    if (const std::optional<MapView> m = r.map(*hosts, keys)) {
      for (const std::string& n : names) {
        if (const Cursor* c = m->find(n)) {
          if (c->node.IsScalar() && !c->node.Scalar().empty()) {
            s.launch.hosts[n] = c->node.Scalar();
          } else {
            r.fail(*c, "expected a host name, got " + Reader::describe(c->node));
          }
        }
      }
    }
  }
  if (!launch) return;
  const std::optional<MapView> m = r.map(*launch, kLaunchKeys);
  if (!m) return;
  if (const Cursor* c = m->find("vendors")) {
    if (const std::optional<MapView> v = r.map(*c, keys)) {
      for (const std::string& n : names) {
        if (const Cursor* e = v->find(n)) {
          if (const auto vendor = r.keyword(*e, kProcessVendors)) s.launch.vendors[n] = *vendor;
        }
      }
    }
  }
  if (const Cursor* c = m->find("restart")) {
    if (const std::optional<MapView> v = r.map(*c, kProcessKinds)) {
      for (std::string_view kind : kProcessKinds) {
        if (const Cursor* e = v->find(kind)) {
          RestartConfig& restart = s.launch.restart[std::string(kind)];
          read_restart(r, *e, restart);
          if (restart.policy == RestartPolicy::on_failure && s.timing.clock == Clock::lockstep) {
            r.fail(*e,
                   "expected never: restarts need timing.clock: realtime (a restarted lockstep "
                   "process would start again from step 0 while the others wait at the step "
                   "they reached)");
          }
        }
      }
    }
  }
  LaunchConfig& l = s.launch;
  if (const Cursor* c = m->find("grace_period")) {
    l.grace_period = r.number(*c, Sign::positive, "s").value_or(l.grace_period);
  }
  if (const Cursor* c = m->find("start_timeout")) {
    l.start_timeout = r.number(*c, Sign::positive, "s").value_or(l.start_timeout);
  }
  if (const Cursor* c = m->find("wait_report")) {
    l.wait_report = r.number(*c, Sign::positive, "s").value_or(l.wait_report);
  }
}

}  // namespace smcpc::config::detail
