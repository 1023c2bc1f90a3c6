#include "parse_launch.hpp"

#include <algorithm>
#include <string_view>

namespace smcpc::config::detail {
namespace {

static_assert(schema_enum_is("launch.restart.<kind>", RestartPolicy::never, "never") &&
              schema_enum_is("launch.restart.<kind>", RestartPolicy::on_failure, "on-failure"));

std::vector<std::string_view> views(const std::vector<std::string>& names) {
  return {names.begin(), names.end()};
}

// `kind: never`, `kind: on-failure` or `kind: {policy: on-failure, retries: 3, backoff: 0.5}`.
void read_restart(Reader& r, const Cursor& at, RestartConfig& out) {
  constexpr const SchemaEntry& kind = schema_at("launch.restart.<kind>");
  if (at.node.IsScalar()) {
    out.policy = r.enumerated<RestartPolicy>(at, kind).value_or(out.policy);
    return;
  }
  const std::optional<MapView> m = r.map(at, kind);
  if (!m) return;
  r.read(*m, schema_at("launch.restart.<kind>.policy"), out.policy);
  r.read(*m, schema_at("launch.restart.<kind>.retries"), out.retries);
  r.read(*m, schema_at("launch.restart.<kind>.backoff"), out.backoff);
}

void read_hosts(Reader& r, const Cursor& hosts, const std::vector<std::string>& names,
                Scenario& s) {
  const std::optional<MapView> m = r.map(hosts, views(names));
  if (!m) return;
  for (const std::string& n : names) {
    const Cursor* c = m->find(n);
    if (c == nullptr) continue;
    if (!c->node.IsScalar() || c->node.Scalar().empty()) {
      r.fail(*c, "expected a host name, got " + Reader::describe(c->node));
    } else if (!std::all_of(c->node.Scalar().begin(), c->node.Scalar().end(), is_host_character)) {
      r.fail(*c, "expected a host name of only " + std::string(kHostCharacters) + ", got " +
                     Reader::describe(c->node));
    } else {
      s.launch.hosts[n] = c->node.Scalar();
    }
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

namespace {

// Secure runs that mix the vendors do not work with Debian's two: between
// Fast DDS 2.9 and Cyclone DDS 0.10 the handshake fails for some pairs of
// participants (docs/security.md#mixed-vendors). Refused, not left to time
// out.
void refuse_mixed_secure(Reader& r, const Cursor& vendors, const Scenario& s) {
  for (const auto& [process, vendor] : s.launch.vendors) {
    if (vendor == s.transport.vendor) continue;
    std::string message = "expected one DDS vendor for every process with transport.security, got ";
    message += process;
    message += " on ";
    message += vendor;
    message += " and transport.vendor ";
    message += s.transport.vendor;
    message +=
        ": between Fast DDS 2.9 and Cyclone DDS 0.10 the authentication handshake fails whenever "
        "the Fast DDS participant begins it (the one of the smaller GUID, which the certificates "
        "decide), so a secure mixed run seldom starts (docs/security.md#mixed-vendors)";
    r.fail(vendors, message);
    return;
  }
}

}  // namespace

void read_launch_sections(Reader& r, const Cursor* hosts, const Cursor* launch,
                          ParsedScenario& out) {
  Scenario& s = out.scenario;
  const std::vector<std::string> names = process_names(s);
  if (hosts) read_hosts(r, *hosts, names, s);
  if (!launch) return;
  const std::optional<MapView> m = r.map(*launch, schema_at("launch"));
  if (!m) return;
  if (const Cursor* c = m->get(schema_at("launch.vendors"))) {
    if (const std::optional<MapView> v = r.map(*c, views(names))) {
      for (const std::string& n : names) {
        if (const Cursor* e = v->find(n)) {
          const auto i = r.keyword_index(*e, schema_at("launch.vendors.<process>"));
          if (i) s.launch.vendors[n] = schema_at("launch.vendors.<process>").values[*i];
        }
      }
    }
    if (!s.transport.security_dir.empty()) refuse_mixed_secure(r, *c, s);
  }
  constexpr const SchemaEntry& restart = schema_at("launch.restart");
  if (const Cursor* c = m->get(restart)) {
    if (const std::optional<MapView> v = r.map(*c, restart)) {
      for (std::string_view kind : schema_keys(restart)) {
        if (const Cursor* e = v->find(kind)) {
          RestartConfig& config = s.launch.restart[std::string(kind)];
          read_restart(r, *e, config);
          if (config.policy == RestartPolicy::on_failure && s.timing.clock == Clock::lockstep) {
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
  r.read(*m, schema_at("launch.grace_period"), l.grace_period);
  r.read(*m, schema_at("launch.start_timeout"), l.start_timeout);
  r.read(*m, schema_at("launch.wait_report"), l.wait_report);
  r.read(*m, schema_at("launch.look_for_runs"), l.look_for_runs);
}

}  // namespace smcpc::config::detail
