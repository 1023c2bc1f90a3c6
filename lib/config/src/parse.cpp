#include "parse.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "parse_launch.hpp"
#include "parse_sections.hpp"

namespace smcpc::config::detail {
namespace {

static_assert(schema_enum_is("transport.network", Network::loopback, "loopback") &&
              schema_enum_is("transport.network", Network::lan, "lan"));
static_assert(schema_enum_is("timing.clock", Clock::lockstep, "lockstep") &&
              schema_enum_is("timing.clock", Clock::realtime, "realtime"));
static_assert(schema_enum_is("controller.observer.kind", ObserverKind::kalman, "kalman") &&
              schema_enum_is("controller.observer.kind", ObserverKind::poles, "poles"));
static_assert(schema_enum_is("controller.command_tail", CommandTail::hold, "hold") &&
              schema_enum_is("controller.command_tail", CommandTail::predicted, "predicted"));

/// Relative tolerance for "duration is a whole number of steps".
constexpr double kStepTolerance = 1e-9;

class Parser {
 public:
  explicit Parser(Reader& reader) : r_(reader) {}

  ParsedScenario run(const Cursor& root, const std::string& default_name) {
    ParsedScenario out;
    out.scenario.name = default_name;
    const std::optional<MapView> top = r_.map(root, kSchemaRoot);
    if (!top) {
      return out;
    }
    if (const Cursor* name = top->get(schema_at("name"))) {
      if (name->node.IsScalar() && !name->node.Scalar().empty()) {
        out.scenario.name = name->node.Scalar();
      } else {
        r_.fail(*name, "expected a non-empty string, got " + Reader::describe(name->node));
      }
    }
    if (const Cursor* timing = top->get(schema_at("timing"))) {
      read_timing(*timing, out.scenario.timing);
    }
    if (const Cursor* transport = top->get(schema_at("transport"))) {
      read_transport(*transport, out.scenario.transport);
    }
    if (const Cursor* clouds = top->get(schema_at("clouds"))) {
      read_clouds(*clouds, out);
    }
    if (const Cursor* links = top->get(schema_at("links"))) {
      read_links(*links, out);
    }
    ControllerConfig defaults;
    if (const Cursor* controller = top->get(schema_at("controller"))) {
      read_controller(*controller, defaults);
    }
    if (!q_given_ && sample_time_) {
      // The built-in q must suit this file's T too.
      check_qt(*sample_time_, defaults.q);
    }
    if (const Cursor* agents = top->get(schema_at("agents"))) {
      read_agents(*agents, defaults, out);
    }
    if (const Cursor* plant = top->get(schema_at("plant"))) {
      read_plant(r_, *plant, out.scenario.plant);
    }
    if (const Cursor* devices = top->get(schema_at("devices"))) {
      read_devices(r_, *devices, out);
    }
    if (const Cursor* network = top->get(schema_at("network"))) {
      read_network(r_, *network, out);
    }
    read_launch_sections(r_, top->get(schema_at("hosts")), top->get(schema_at("launch")), out);
    return out;
  }

 private:
  void read_timing(const Cursor& at, Timing& timing) {
    const std::optional<MapView> m = r_.map(at, schema_at("timing"));
    if (!m) {
      return;
    }
    bool t_ok = true;
    constexpr const SchemaEntry& sample_time = schema_at("timing.sample_time");
    if (const Cursor* c = m->get(sample_time)) {
      t_ok = r_.read(*m, sample_time, timing.sample_time);
      sample_time_ = *c;
    }
    if (t_ok) {
      T_ = timing.sample_time;
    }
    constexpr const SchemaEntry& duration = schema_at("timing.duration");
    if (const Cursor* c = m->get(duration)) {
      const auto d = r_.number(*c, duration);
      timing.duration = d.value_or(0.0);
      if (d && t_ok) {
        const double steps = *d / timing.sample_time;
        if (std::abs(steps - std::round(steps)) > kStepTolerance * steps) {
          r_.fail(*c, format_number(*d) + " s is not a whole multiple of sample_time " +
                          format_number(timing.sample_time) + " s (" + format_number(steps) +
                          " steps)");
        }
      }
    }
    r_.read(*m, schema_at("timing.clock"), timing.clock);
  }

  void read_transport(const Cursor& at, Transport& transport) {
    const std::optional<MapView> m = r_.map(at, schema_at("transport"));
    if (!m) {
      return;
    }
    r_.read(*m, schema_at("transport.vendor"), transport.vendor);
    r_.read(*m, schema_at("transport.domain_id"), transport.domain_id);
    if (const Cursor* c = m->get(schema_at("transport.run_id"))) {
      if (auto id = r_.name(*c)) {
        if (id->size() > config::kMaxRunIdLength) {
          r_.fail(*c, "expected a run id of at most " + std::to_string(config::kMaxRunIdLength) +
                          " characters, got " + std::to_string(id->size()));
        } else {
          transport.run_id = std::move(*id);
        }
      }
    }
    read_transport_network(*m, transport);
    if (const Cursor* c = m->get(schema_at("transport.security"))) {
      read_security(*c, transport);
    }
    if (const Cursor* c = m->get(schema_at("transport.qos"))) {
      read_qos(*c, transport.qos);
    }
  }

  // transport.network, .interface and .peers; the last two only with lan
  // (whether the interface exists is a question for the host that runs a
  // process, see services/common/lan.hpp).
  void read_transport_network(const MapView& m, Transport& transport) {
    r_.read(m, schema_at("transport.network"), transport.network);
    const bool lan = transport.network == Network::lan;
    auto lan_only = [&](const Cursor& c, std::string_view key) {
      if (!lan)
        r_.fail(c, std::string(key) + " is for transport.network: lan (this run is on loopback)");
      return lan;
    };
    if (const Cursor* c = m.get(schema_at("transport.interface"))) {
      if (!c->node.IsScalar() || c->node.Scalar().empty() ||
          !std::all_of(c->node.Scalar().begin(), c->node.Scalar().end(), is_host_character)) {
        r_.fail(*c, "expected an interface name or IPv4 address (only " +
                        std::string(kHostCharacters) + "), got " + Reader::describe(c->node));
      } else if (lan_only(*c, "transport.interface")) {
        transport.interface = c->node.Scalar();
        transport.interface_mark = r_.mark(*c);
      }
    }
    if (const Cursor* c = m.get(schema_at("transport.peers"))) {
      std::vector<std::string> peers;
      if (const auto list = r_.list(*c, "a list of IPv4 addresses")) {
        for (const Cursor& entry : *list) {
          if (entry.node.IsScalar() && is_ipv4(entry.node.Scalar())) {
            peers.push_back(entry.node.Scalar());
          } else {
            r_.fail(entry, "expected an IPv4 address as a dotted quad (such as 192.0.2.10), got " +
                               Reader::describe(entry.node));
          }
        }
      }
      if (lan_only(*c, "transport.peers")) transport.peers = std::move(peers);
    }
  }

  // transport.security: the directory; its contents are checked by the
  // process that uses it (services/common/secure_files.hpp).
  void read_security(const Cursor& at, Transport& transport) {
    const std::optional<MapView> m = r_.map(at, schema_at("transport.security"));
    if (!m) return;
    constexpr const SchemaEntry& dir = schema_at("transport.security.dir");
    if (const Cursor* c = m->get(dir)) {
      if (!c->node.IsScalar() || c->node.Scalar().empty()) {
        r_.fail(*c, "expected the directory that `smcpc security init` made, got " +
                        Reader::describe(c->node));
        return;
      }
      transport.security_dir = c->node.Scalar();
      transport.security_mark = r_.mark(at);
    }
    // DDS Security names its domains 0..230 in Cyclone's documents.
    constexpr int kMostSecureDomain = 230;
    if (transport.domain_id > kMostSecureDomain) {
      r_.fail(at, "expected transport.domain_id at most " + std::to_string(kMostSecureDomain) +
                      " with transport.security (Cyclone DDS's security documents take domain "
                      "ids 0..230), got " +
                      std::to_string(transport.domain_id));
    }
  }

  void read_qos(const Cursor& at, QosConfig& qos) {
    const std::optional<MapView> m = r_.map(at, schema_at("transport.qos"));
    if (!m) {
      return;
    }
    r_.read(*m, schema_at("transport.qos.depth"), qos.depth);
    r_.read(*m, schema_at("transport.qos.heartbeat"), qos.heartbeat);
    constexpr const SchemaEntry& topics = schema_at("transport.qos.topics");
    const Cursor* t = m->get(topics);
    const std::optional<MapView> tm = t ? r_.map(*t, topics) : std::nullopt;
    if (!tm) {
      return;
    }
    constexpr const SchemaEntry& topic = schema_at("transport.qos.topics.<topic>");
    for (std::string_view key : schema_keys(topics)) {
      const Cursor* c = tm->find(key);
      const std::optional<MapView> q = c ? r_.map(*c, topic) : std::nullopt;
      if (!q) {
        continue;
      }
      TopicQosConfig& out = qos.topics[std::string(key)];
      r_.read(*q, schema_at("transport.qos.topics.<topic>.depth"), out.depth);
      r_.read(*q, schema_at("transport.qos.topics.<topic>.reliable"), out.reliable);
    }
  }

  void read_clouds(const Cursor& at, ParsedScenario& out) {
    constexpr const SchemaEntry& clouds = schema_at("clouds");
    const auto list = r_.list(at, "a non-empty list of clouds");
    if (!list) {
      return;
    }
    if (list->size() < clouds.count) {
      r_.fail(at, "expected a non-empty list of clouds, got an empty list");
    }
    for (const Cursor& element : *list) {
      const std::optional<MapView> m = r_.map(element, clouds);
      if (!m) {
        continue;
      }
      Cloud cloud;
      CloudMarks marks;
      cloud.mark = r_.mark(element);
      const Cursor* name = m->get(schema_at("clouds[].name"));
      const std::optional<std::string> n = name ? r_.name(*name) : std::nullopt;
      if (const Cursor* c = m->get(schema_at("clouds[].intra_delay"))) {
        const auto d = r_.integer(*c, schema_at("clouds[].intra_delay"));
        cloud.intra_delay = d.value_or(0);
        marks.intra_delay = r_.mark(*c);
        marks.intra_delay_ok = d.has_value();
      }
      if (const Cursor* c = m->get(schema_at("clouds[].agents"))) {
        marks.agents = read_names(r_, *c, "a list of agent names");
        for (const NameRef& agent : marks.agents) {
          cloud.agents.push_back(agent.name);
        }
      }
      if (n) {
        cloud.name = *n;
        marks.name = r_.mark(*name);
        out.scenario.clouds.push_back(std::move(cloud));
        out.clouds.push_back(std::move(marks));
      }
    }
  }

  void read_links(const Cursor& at, ParsedScenario& out) {
    const auto list = r_.list(at, "a list of links");
    if (!list) {
      return;
    }
    constexpr const SchemaEntry& clouds = schema_at("links[].clouds");
    const std::string expected = "a list of " + std::to_string(clouds.count) + " cloud names";
    for (const Cursor& element : *list) {
      const std::optional<MapView> m = r_.map(element, schema_at("links"));
      if (!m) {
        continue;
      }
      Link link;
      LinkMarks marks;
      link.mark = r_.mark(element);
      bool ok = true;
      if (const Cursor* c = m->get(clouds)) {
        if (c->node.IsSequence() && c->node.size() == clouds.count) {
          marks.clouds = read_names(r_, *c, expected);
          ok = marks.clouds.size() == clouds.count;
        } else {
          r_.fail(*c, "expected " + expected + ", got " + Reader::describe(c->node));
          ok = false;
        }
      } else {
        ok = false;
      }
      if (const Cursor* c = m->get(schema_at("links[].delay"))) {
        const auto d = r_.integer(*c, schema_at("links[].delay"));
        link.delay = d.value_or(0);
        marks.delay = r_.mark(*c);
        marks.delay_ok = d.has_value();
      }
      if (ok) {
        link.clouds = {marks.clouds[0].name, marks.clouds[1].name};
        out.scenario.links.push_back(std::move(link));
        out.links.push_back(std::move(marks));
      }
    }
  }

  void check_qt(const Cursor& at, const Vec3& q) {
    if (!T_) {
      return;
    }
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double qt = q[axis] * *T_;
      if (1.0 - qt <= 0.0) {
        r_.fail(at, "1 - q T must be positive on every axis, but on " +
                        std::string(schema_values::kAxes[axis]) +
                        " q T = " + format_number(q[axis]) + " * " + format_number(*T_) + " = " +
                        format_number(qt));
      }
    }
  }

  // Reads the keys present onto `into`: the per-agent section is read onto a
  // copy of the defaults, which makes the merge key by key at every depth.
  void read_controller(const Cursor& at, ControllerConfig& into) {
    const std::optional<MapView> m = r_.map(at, schema_at("controller"));
    if (!m) {
      return;
    }
    constexpr const SchemaEntry& q = schema_at("controller.q");
    if (const Cursor* c = m->get(q)) {
      if (r_.read(*m, q, into.q)) {
        check_qt(*c, into.q);
      }
      q_given_ = true;
    }
    r_.read(*m, schema_at("controller.c"), into.c);
    r_.read(*m, schema_at("controller.eps"), into.eps);
    read_zeta(*m, into);
    if (const Cursor* c = m->get(schema_at("controller.horizon"))) {
      if (const std::optional<MapView> h = r_.map(*c, schema_at("controller.horizon"))) {
        r_.read(*h, schema_at("controller.horizon.Nu"), into.Nu);
        r_.read(*h, schema_at("controller.horizon.Ny"), into.Ny);
      }
    }
    r_.read(*m, schema_at("controller.W_neighbor"), into.W_neighbor);
    r_.read(*m, schema_at("controller.W_self"), into.W_self);
    if (const Cursor* c = m->get(schema_at("controller.observer"))) {
      read_observer(*c, into.observer);
    }
    r_.read(*m, schema_at("controller.prediction"), into.prediction);
    r_.read(*m, schema_at("controller.cooperation"), into.cooperation);
    r_.read(*m, schema_at("controller.saturation"), into.saturation);
    r_.read(*m, schema_at("controller.command_tail"), into.command_tail);
    r_.read(*m, schema_at("controller.neighbor_timeout"), into.neighbor_timeout);
  }

  // zeta: the row's keyword (auto) or its numbers.
  void read_zeta(const MapView& m, ControllerConfig& into) {
    constexpr const SchemaEntry& zeta = schema_at("controller.zeta");
    const Cursor* c = m.get(zeta);
    if (c == nullptr) {
      return;
    }
    if (c->node.IsScalar() && c->node.Scalar() == zeta.values[0]) {
      into.zeta.reset();
    } else if (c->node.IsSequence()) {
      if (const auto z = r_.numbers(*c, zeta)) {
        into.zeta = Vec3{(*z)[0], (*z)[1], (*z)[2]};
      }
    } else {
      r_.fail(*c, "expected " + std::string(zeta.values[0]) + " or a list of " +
                      std::to_string(zeta.count) + " positive numbers, got " +
                      Reader::describe(c->node));
    }
  }

  void read_observer(const Cursor& at, ObserverConfig& into) {
    const std::optional<MapView> m = r_.map(at, schema_at("controller.observer"));
    if (!m) {
      return;
    }
    r_.read(*m, schema_at("controller.observer.kind"), into.kind);
    r_.read(*m, schema_at("controller.observer.process_noise"), into.process_noise);
    r_.read(*m, schema_at("controller.observer.measurement_noise"), into.measurement_noise);
    constexpr const SchemaEntry& poles = schema_at("controller.observer.poles");
    const Cursor* c = m->get(poles);
    const auto p = c ? r_.numbers(*c, poles) : std::nullopt;
    if (!p) {
      return;
    }
    bool ok = true;
    for (std::size_t i = 0; i < p->size(); ++i) {
      if (!poles.interval.contains((*p)[i])) {
        r_.fail(c->element(i), "expected a pole in " + interval_text(poles.interval) + ", got " +
                                   format_number((*p)[i]));
        ok = false;
      }
    }
    if (ok) {
      into.poles = {(*p)[0], (*p)[1]};
    }
  }

  void read_agents(const Cursor& at, const ControllerConfig& defaults, ParsedScenario& out) {
    constexpr const SchemaEntry& agents = schema_at("agents");
    const auto list = r_.list(at, "a non-empty list of agents");
    if (!list) {
      return;
    }
    if (list->size() < agents.count) {
      r_.fail(at, "expected a non-empty list of agents, got an empty list");
    }
    for (const Cursor& element : *list) {
      if (const std::optional<MapView> m = r_.map(element, agents)) {
        read_agent(element, *m, defaults, out);
      }
    }
  }

  void read_agent(const Cursor& element, const MapView& m, const ControllerConfig& defaults,
                  ParsedScenario& out) {
    Agent agent;
    AgentMarks marks;
    agent.mark = r_.mark(element);
    agent.controller = defaults;
    const Cursor* name = m.get(schema_at("agents[].name"));
    const std::optional<std::string> n = name ? r_.name(*name) : std::nullopt;
    r_.read(m, schema_at("agents[].mass"), agent.mass);
    r_.read(m, schema_at("agents[].inertia"), agent.inertia);
    if (const Cursor* c = m.get(schema_at("agents[].plant"))) {
      if (const std::optional<MapView> body = r_.map(*c, schema_at("agents[].plant"))) {
        r_.read(*body, schema_at("agents[].plant.mass"), agent.plant.mass);
        r_.read(*body, schema_at("agents[].plant.inertia"), agent.plant.inertia);
      }
    }
    read_board(m, agent);
    r_.read(m, schema_at("agents[].sensor_delay"), agent.sensor_delay);
    marks.actuator_delay_ok =
        r_.read(m, schema_at("agents[].actuator_delay"), agent.actuator_delay);
    if (const Cursor* c = m.get(schema_at("agents[].initial"))) {
      if (const std::optional<MapView> p = r_.map(*c, schema_at("agents[].initial"))) {
        r_.read(*p, schema_at("agents[].initial.x"), agent.initial.x);
        r_.read(*p, schema_at("agents[].initial.y"), agent.initial.y);
        r_.read(*p, schema_at("agents[].initial.phi"), agent.initial.phi);
      }
    }
    read_reference(m, agent);
    if (const Cursor* c = m.get(schema_at("agents[].neighbors"))) {
      marks.neighbors = read_names(r_, *c, "a list of agent names");
      for (const NameRef& neighbor : marks.neighbors) {
        agent.neighbors.push_back(neighbor.name);
      }
    }
    if (const Cursor* c = m.get(schema_at("agents[].controller"))) {
      read_controller(*c, agent.controller);
    }
    if (n) {
      agent.name = *n;
      marks.name = r_.mark(*name);
      out.scenario.agents.push_back(std::move(agent));
      out.agents.push_back(std::move(marks));
    }
  }

  void read_board(const MapView& m, Agent& agent) {
    static constexpr EndpointRows kRows{schema_at("agents[].board"),
                                        schema_at("agents[].board.host"),
                                        schema_at("agents[].board.port")};
    const Cursor* c = m.get(kRows.map);
    if (c == nullptr) {
      return;
    }
    UdpEndpoint board{"", 0};
    const EndpointRead read = read_endpoint(r_, *c, kRows, board);
    if (read.ok && (board.host.empty() || !read.port)) {
      r_.fail(*c,
              "expected a board address with both host and port, such as "
              "{host: 192.168.1.21, port: 8899}");
    } else if (read.ok) {
      agent.board = board;
    }
  }

  void read_reference(const MapView& m, Agent& agent) {
    constexpr const SchemaEntry& reference = schema_at("agents[].reference");
    const Cursor* c = m.get(reference);
    const std::optional<MapView> p = c ? r_.map(*c, reference) : std::nullopt;
    if (!p) {
      return;
    }
    const std::span<const std::string_view> axes = schema_keys(reference);
    for (std::size_t axis = 0; axis < axes.size(); ++axis) {
      if (const Cursor* a = p->find(axes[axis])) {
        agent.reference[axis] = read_reference_axis(r_, *a);
      }
    }
  }

  Reader& r_;
  std::optional<double> T_;            // sample time, when valid
  std::optional<Cursor> sample_time_;  // where it was given
  bool q_given_ = false;
};

}  // namespace

std::vector<NameRef> read_names(Reader& r, const Cursor& at, std::string_view expected) {
  std::vector<NameRef> names;
  if (const auto list = r.list(at, expected)) {
    for (const Cursor& entry : *list) {
      if (const auto n = r.name(entry)) {
        names.push_back({*n, r.mark(entry)});
      }
    }
  }
  return names;
}

ParsedScenario parse_scenario(Reader& reader, const Cursor& root, const std::string& default_name) {
  return Parser(reader).run(root, default_name);
}

}  // namespace smcpc::config::detail
