#include "parse.hpp"

#include "parse_launch.hpp"

#include <climits>
#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>

namespace smcpc::config::detail {
namespace {

constexpr std::string_view kTopKeys[] = {"name",    "timing",     "transport", "clouds",
                                         "links",   "controller", "agents",    "plant",
                                         "devices", "hosts",      "launch"};
constexpr std::string_view kTimingKeys[] = {"sample_time", "duration", "clock"};
constexpr std::string_view kClocks[] = {"lockstep", "realtime"};
constexpr std::string_view kTransportKeys[] = {"vendor", "domain_id", "qos"};
constexpr std::string_view kQosKeys[] = {"depth", "heartbeat", "topics"};
constexpr std::string_view kTopicKeys[] = {"pose",      "prediction", "command",
                                           "actuation", "truth",      "status"};
constexpr std::string_view kTopicQosKeys[] = {"depth", "reliable"};
constexpr std::string_view kVendors[] = {"inprocess", "fastdds", "cyclonedds"};
constexpr std::string_view kCloudKeys[] = {"name", "intra_delay", "agents"};
constexpr std::string_view kLinkKeys[] = {"clouds", "delay"};
constexpr std::string_view kControllerKeys[] = {
    "q",      "c",        "eps",        "zeta",        "horizon",    "W_neighbor",
    "W_self", "observer", "prediction", "cooperation", "saturation", "neighbor_timeout"};
constexpr std::string_view kHorizonKeys[] = {"Nu", "Ny"};
constexpr std::string_view kObserverKeys[] = {"kind", "process_noise", "measurement_noise",
                                              "poles"};
constexpr std::string_view kObserverKinds[] = {"kalman", "poles"};
constexpr std::string_view kAgentKeys[] = {"name",      "mass",         "inertia",        "plant",
                                           "board",     "sensor_delay", "actuator_delay", "initial",
                                           "reference", "neighbors",    "controller"};
constexpr std::string_view kBodyKeys[] = {"mass", "inertia"};
constexpr std::string_view kPlantKeys[] = {"model", "substeps", "thrusters", "disturbance",
                                           "vicon"};
constexpr std::string_view kPlantModels[] = {"discrete", "table"};
constexpr std::string_view kThrusterKeys[] = {"position", "direction", "force", "min_pulse"};
constexpr std::string_view kDisturbanceKeys[] = {"constant_force", "constant_torque",
                                                 "random_force", "thrust_error", "seed"};
constexpr std::string_view kViconKeys[] = {"rate", "noise", "dropout", "seed"};
constexpr std::string_view kDevicesKeys[] = {"plant", "sensor_gateway", "fail_safe_steps",
                                             "resend_timeout", "actuator_gateways"};
constexpr std::string_view kEndpointKeys[] = {"host", "port"};
constexpr std::string_view kGatewayKeys[] = {"name", "agents"};
constexpr std::string_view kAxes[] = {"x", "y", "phi"};
constexpr std::string_view kReferenceKinds[] = {"constant", "ramp", "step", "sine"};
constexpr std::string_view kRampKeys[] = {"start", "rate", "until"};
constexpr std::string_view kStepKeys[] = {"before", "after", "at"};
constexpr std::string_view kSineKeys[] = {"offset", "amplitude", "period", "phase"};

/// Relative tolerance for "duration is a whole number of steps".
constexpr double kStepTolerance = 1e-9;

/// RK4 sub-steps per sample period below which the table physics is too coarse.
constexpr int kMinSubsteps = 10;

/// A planar body needs at least n + 1 = 4 one-sided (on/off) thrusters to
/// positively span its 3-dimensional wrench space. Whether a given layout does
/// is decided by smcpc::devices::validate_layout (lib/devices), which also caps
/// the count; lib/config does not depend on lib/devices, so the consumer that
/// builds the plant from plant.thrusters must call it.
constexpr std::size_t kMinThrusters = 4;

/// How far a thruster direction's length may be from 1 (it is then normalised,
/// since lib/devices requires unit length to 1e-9).
constexpr double kUnitTolerance = 1e-6;

// A dotted-quad IPv4 address: four decimal parts 0..255, without leading zeros
// (which some parsers read as octal), as inet_pton(AF_INET) accepts.
bool is_ipv4(std::string_view text) {
  int parts = 0;
  std::size_t i = 0;
  while (true) {
    const std::size_t start = i;
    int value = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9' && i - start < 3) {
      value = value * 10 + (text[i] - '0');
      ++i;
    }
    const std::size_t digits = i - start;
    if (digits == 0 || value > 255 || (digits > 1 && text[start] == '0')) {
      return false;
    }
    ++parts;
    if (i == text.size()) {
      return parts == 4;
    }
    if (text[i] != '.' || parts == 4) {
      return false;
    }
    ++i;
  }
}

std::string show(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

class Parser {
 public:
  explicit Parser(Reader& reader) : r_(reader) {}

  ParsedScenario run(const Cursor& root, const std::string& default_name) {
    ParsedScenario out;
    out.scenario.name = default_name;
    const std::optional<MapView> top = r_.map(root, kTopKeys);
    if (!top) {
      return out;
    }
    if (const Cursor* name = top->find("name")) {
      if (name->node.IsScalar() && !name->node.Scalar().empty()) {
        out.scenario.name = name->node.Scalar();
      } else {
        r_.fail(*name, "expected a non-empty string, got " + Reader::describe(name->node));
      }
    }
    if (const Cursor* timing = top->require("timing")) {
      read_timing(*timing, out.scenario.timing);
    }
    if (const Cursor* transport = top->find("transport")) {
      read_transport(*transport, out.scenario.transport);
    }
    if (const Cursor* clouds = top->require("clouds")) {
      read_clouds(*clouds, out);
    }
    if (const Cursor* links = top->find("links")) {
      read_links(*links, out);
    }
    ControllerConfig defaults;
    if (const Cursor* controller = top->find("controller")) {
      read_controller(*controller, defaults);
    }
    if (!q_given_ && sample_time_) {
      // The built-in q must suit this file's T too.
      check_qt(*sample_time_, defaults.q);
    }
    if (const Cursor* agents = top->require("agents")) {
      read_agents(*agents, defaults, out);
    }
    if (const Cursor* plant = top->find("plant")) {
      read_plant(*plant, out.scenario.plant);
    }
    if (const Cursor* devices = top->find("devices")) {
      read_devices(*devices, out);
    }
    read_launch_sections(r_, top->find("hosts"), top->find("launch"), out);
    return out;
  }

 private:
  void read_timing(const Cursor& at, Timing& timing) {
    const std::optional<MapView> m = r_.map(at, kTimingKeys);
    if (!m) {
      return;
    }
    bool t_ok = true;
    if (const Cursor* c = m->find("sample_time")) {
      const auto t = r_.number(*c, Sign::positive, "s");
      t_ok = t.has_value();
      timing.sample_time = t.value_or(timing.sample_time);
      sample_time_ = *c;
    }
    if (t_ok) {
      T_ = timing.sample_time;
    }
    if (const Cursor* c = m->require("duration")) {
      const auto d = r_.number(*c, Sign::positive, "s");
      timing.duration = d.value_or(0.0);
      if (d && t_ok) {
        const double steps = *d / timing.sample_time;
        if (std::abs(steps - std::round(steps)) > kStepTolerance * steps) {
          r_.fail(*c, show(*d) + " s is not a whole multiple of sample_time " +
                          show(timing.sample_time) + " s (" + show(steps) + " steps)");
        }
      }
    }
    if (const Cursor* c = m->find("clock")) {
      if (const auto clock = r_.keyword(*c, kClocks)) {
        timing.clock = *clock == "realtime" ? Clock::realtime : Clock::lockstep;
      }
    }
  }

  void read_transport(const Cursor& at, Transport& transport) {
    const std::optional<MapView> m = r_.map(at, kTransportKeys);
    if (!m) {
      return;
    }
    if (const Cursor* c = m->find("vendor")) {
      transport.vendor = r_.keyword(*c, kVendors).value_or(transport.vendor);
    }
    if (const Cursor* c = m->find("domain_id")) {
      transport.domain_id = r_.integer(*c, 0, 232).value_or(transport.domain_id);
    }
    if (const Cursor* c = m->find("qos")) read_qos(*c, transport.qos);
  }

  void read_qos(const Cursor& at, QosConfig& qos) {
    const std::optional<MapView> m = r_.map(at, kQosKeys);
    if (!m) return;
    if (const Cursor* c = m->find("depth"))
      qos.depth = r_.integer(*c, 1, 100000).value_or(qos.depth);
    if (const Cursor* c = m->find("heartbeat")) {
      qos.heartbeat = r_.number(*c, Sign::positive, "s").value_or(qos.heartbeat);
    }
    const Cursor* topics = m->find("topics");
    if (topics == nullptr) return;
    const std::optional<MapView> tm = r_.map(*topics, kTopicKeys);
    if (!tm) return;
    for (std::string_view key : kTopicKeys) {
      const Cursor* t = tm->find(key);
      if (t == nullptr) continue;
      const std::optional<MapView> q = r_.map(*t, kTopicQosKeys);
      if (!q) continue;
      TopicQosConfig& out = qos.topics[std::string(key)];
      if (const Cursor* c = q->find("depth")) out.depth = r_.integer(*c, 1, 100000);
      if (const Cursor* c = q->find("reliable")) out.reliable = r_.boolean(*c);
    }
  }

  // A list of names; each entry that is a name is kept with its position.
  std::vector<NameRef> read_names(const Cursor& at, std::string_view expected) {
    std::vector<NameRef> names;
    if (const auto list = r_.list(at, expected)) {
      for (const Cursor& entry : *list) {
        if (const auto n = r_.name(entry)) {
          names.push_back({*n, r_.mark(entry)});
        }
      }
    }
    return names;
  }

  void read_clouds(const Cursor& at, ParsedScenario& out) {
    const auto list = r_.list(at, "a non-empty list of clouds");
    if (!list) {
      return;
    }
    if (list->empty()) {
      r_.fail(at, "expected a non-empty list of clouds, got an empty list");
    }
    for (const Cursor& element : *list) {
      const std::optional<MapView> m = r_.map(element, kCloudKeys);
      if (!m) {
        continue;
      }
      Cloud cloud;
      CloudMarks marks;
      cloud.mark = r_.mark(element);
      const Cursor* name = m->require("name");
      const std::optional<std::string> n = name ? r_.name(*name) : std::nullopt;
      if (const Cursor* c = m->require("intra_delay")) {
        const auto d = r_.steps(*c);
        cloud.intra_delay = d.value_or(0);
        marks.intra_delay = r_.mark(*c);
        marks.intra_delay_ok = d.has_value();
      }
      if (const Cursor* c = m->require("agents")) {
        marks.agents = read_names(*c, "a list of agent names");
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
    for (const Cursor& element : *list) {
      const std::optional<MapView> m = r_.map(element, kLinkKeys);
      if (!m) {
        continue;
      }
      Link link;
      LinkMarks marks;
      link.mark = r_.mark(element);
      bool ok = true;
      if (const Cursor* c = m->require("clouds")) {
        if (c->node.IsSequence() && c->node.size() == 2) {
          marks.clouds = read_names(*c, "a list of 2 cloud names");
          ok = marks.clouds.size() == 2;
        } else {
          r_.fail(*c, "expected a list of 2 cloud names, got " + Reader::describe(c->node));
          ok = false;
        }
      } else {
        ok = false;
      }
      if (const Cursor* c = m->require("delay")) {
        const auto d = r_.steps(*c);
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
        r_.fail(at, "1 - q T must be positive on every axis, but on " + std::string(kAxes[axis]) +
                        " q T = " + show(q[axis]) + " * " + show(*T_) + " = " + show(qt));
      }
    }
  }

  // Reads the keys present onto `into`: the per-agent section is read onto a
  // copy of the defaults, which makes the merge key by key at every depth.
  void read_controller(const Cursor& at, ControllerConfig& into) {
    const std::optional<MapView> m = r_.map(at, kControllerKeys);
    if (!m) {
      return;
    }
    if (const Cursor* c = m->find("q")) {
      if (const auto q = r_.vec3(*c, Sign::positive, "1/s")) {
        into.q = *q;
        check_qt(*c, *q);
      }
      q_given_ = true;
    }
    if (const Cursor* c = m->find("c")) {
      into.c = r_.vec3(*c, Sign::positive, "1/s").value_or(into.c);
    }
    if (const Cursor* c = m->find("eps")) {
      into.eps = r_.vec3(*c, Sign::positive).value_or(into.eps);
    }
    if (const Cursor* c = m->find("zeta")) {
      if (c->node.IsScalar() && c->node.Scalar() == "auto") {
        into.zeta.reset();
      } else if (c->node.IsSequence()) {
        if (const auto z = r_.vec3(*c, Sign::positive)) {
          into.zeta = *z;
        }
      } else {
        r_.fail(*c,
                "expected auto or a list of 3 positive numbers, got " + Reader::describe(c->node));
      }
    }
    if (const Cursor* c = m->find("horizon")) {
      if (const std::optional<MapView> h = r_.map(*c, kHorizonKeys)) {
        if (const Cursor* nu = h->find("Nu")) {
          into.Nu = r_.integer(*nu, 0, INT_MAX).value_or(into.Nu);
        }
        if (const Cursor* ny = h->find("Ny")) {
          into.Ny = r_.integer(*ny, 1, INT_MAX).value_or(into.Ny);
        }
      }
    }
    if (const Cursor* c = m->find("W_neighbor")) {
      into.W_neighbor = r_.vec3(*c, Sign::non_negative).value_or(into.W_neighbor);
    }
    if (const Cursor* c = m->find("W_self")) {
      into.W_self = r_.vec3(*c, Sign::positive).value_or(into.W_self);
    }
    if (const Cursor* c = m->find("observer")) {
      read_observer(*c, into.observer);
    }
    if (const Cursor* c = m->find("prediction")) {
      into.prediction = r_.boolean(*c).value_or(into.prediction);
    }
    if (const Cursor* c = m->find("cooperation")) {
      into.cooperation = r_.boolean(*c).value_or(into.cooperation);
    }
    if (const Cursor* c = m->find("saturation")) {
      into.saturation = r_.boolean(*c).value_or(into.saturation);
    }
    if (const Cursor* c = m->find("neighbor_timeout")) {
      into.neighbor_timeout = r_.integer(*c, 1, 1000000).value_or(into.neighbor_timeout);
    }
  }

  void read_observer(const Cursor& at, ObserverConfig& into) {
    const std::optional<MapView> m = r_.map(at, kObserverKeys);
    if (!m) {
      return;
    }
    if (const Cursor* c = m->find("kind")) {
      if (const auto kind = r_.keyword(*c, kObserverKinds)) {
        into.kind = *kind == "poles" ? ObserverKind::poles : ObserverKind::kalman;
      }
    }
    if (const Cursor* c = m->find("process_noise")) {
      into.process_noise = r_.vec3(*c, Sign::positive).value_or(into.process_noise);
    }
    if (const Cursor* c = m->find("measurement_noise")) {
      into.measurement_noise = r_.vec3(*c, Sign::positive).value_or(into.measurement_noise);
    }
    if (const Cursor* c = m->find("poles")) {
      if (const auto poles = r_.numbers(*c, 2, Sign::any)) {
        bool ok = true;
        for (std::size_t i = 0; i < 2; ++i) {
          if (!((*poles)[i] > -1.0 && (*poles)[i] < 1.0)) {
            r_.fail(c->element(i), "expected a pole in (-1, 1), got " + show((*poles)[i]));
            ok = false;
          }
        }
        if (ok) {
          into.poles = {(*poles)[0], (*poles)[1]};
        }
      }
    }
  }

  // Missing fields: the offset-like ones (ramp start, step before, sine offset,
  // amplitude and phase) default to 0; the ones that define the shape (ramp
  // rate and until, step after and at, sine period) are required, since no
  // default for them would be what the author meant.
  control::AxisReference read_axis(const Cursor& at) {
    const std::optional<MapView> m = r_.map(at, kReferenceKinds);
    if (!m) {
      return control::ConstantRef{};
    }
    const Cursor* kind_key = nullptr;
    std::string_view kind;
    for (const std::string_view k : kReferenceKinds) {
      const Cursor* key = m->find_key(k);
      if (key == nullptr) {
        continue;
      }
      if (kind_key == nullptr) {
        kind_key = key;
        kind = k;
      } else {
        r_.error(*key, "two kinds of reference in " + at.display + ": '" + std::string(kind) +
                           "' and '" + std::string(k) +
                           "'; give exactly one of: constant, ramp, "
                           "step, sine");
      }
    }
    if (kind_key == nullptr) {
      // An unknown kind was already reported as an unknown key.
      if (at.node.size() == 0) {
        r_.fail(at, "expected exactly one of: constant, ramp, step, sine");
      }
      return control::ConstantRef{};
    }
    const Cursor& value = *m->find(kind);
    if (kind == "constant") {
      return control::ConstantRef{r_.number(value).value_or(0.0)};
    }
    if (kind == "ramp") {
      control::RampRef ramp;
      if (const std::optional<MapView> p = r_.map(value, kRampKeys)) {
        ramp.start = optional_number(*p, "start", Sign::any);
        ramp.rate = required_number(*p, "rate", Sign::any);
        ramp.until = required_number(*p, "until", Sign::non_negative, "s");
      }
      return ramp;
    }
    if (kind == "step") {
      control::StepRef step;
      if (const std::optional<MapView> p = r_.map(value, kStepKeys)) {
        step.before = optional_number(*p, "before", Sign::any);
        step.after = required_number(*p, "after", Sign::any);
        step.at = required_number(*p, "at", Sign::any, "s");
      }
      return step;
    }
    control::SineRef sine;
    if (const std::optional<MapView> p = r_.map(value, kSineKeys)) {
      sine.offset = optional_number(*p, "offset", Sign::any);
      sine.amplitude = optional_number(*p, "amplitude", Sign::any);
      sine.period = required_number(*p, "period", Sign::positive, "s");
      sine.phase = optional_number(*p, "phase", Sign::any, "rad");
    }
    return sine;
  }

  double optional_number(const MapView& m, std::string_view key, Sign sign,
                         std::string_view unit = {}) {
    const Cursor* c = m.find(key);
    return c ? r_.number(*c, sign, unit).value_or(0.0) : 0.0;
  }

  double required_number(const MapView& m, std::string_view key, Sign sign,
                         std::string_view unit = {}) {
    const Cursor* c = m.require(key);
    return c ? r_.number(*c, sign, unit).value_or(0.0) : 0.0;
  }

  void read_agents(const Cursor& at, const ControllerConfig& defaults, ParsedScenario& out) {
    const auto list = r_.list(at, "a non-empty list of agents");
    if (!list) {
      return;
    }
    if (list->empty()) {
      r_.fail(at, "expected a non-empty list of agents, got an empty list");
    }
    for (const Cursor& element : *list) {
      const std::optional<MapView> m = r_.map(element, kAgentKeys);
      if (!m) {
        continue;
      }
      Agent agent;
      AgentMarks marks;
      agent.mark = r_.mark(element);
      agent.controller = defaults;
      const Cursor* name = m->require("name");
      const std::optional<std::string> n = name ? r_.name(*name) : std::nullopt;
      if (const Cursor* c = m->require("mass")) {
        agent.mass = r_.number(*c, Sign::positive, "kg").value_or(0.0);
      }
      if (const Cursor* c = m->require("inertia")) {
        agent.inertia = r_.number(*c, Sign::positive, "kg m^2").value_or(0.0);
      }
      if (const Cursor* c = m->find("plant")) {
        read_body(*c, agent.plant);
      }
      if (const Cursor* c = m->find("board")) {
        UdpEndpoint board{"", 0};
        const EndpointRead read = read_endpoint(*c, board);
        if (read.ok && (board.host.empty() || !read.port)) {
          r_.fail(*c,
                  "expected a board address with both host and port, such as "
                  "{host: 192.168.1.21, port: 8899}");
        } else if (read.ok) {
          agent.board = board;
        }
      }
      if (const Cursor* c = m->require("sensor_delay")) {
        agent.sensor_delay = r_.steps(*c).value_or(0);
      }
      if (const Cursor* c = m->require("actuator_delay")) {
        const auto a = r_.steps(*c);
        agent.actuator_delay = a.value_or(0);
        marks.actuator_delay_ok = a.has_value();
      }
      if (const Cursor* c = m->find("initial")) {
        if (const std::optional<MapView> p = r_.map(*c, kAxes)) {
          agent.initial.x = optional_number(*p, "x", Sign::any, "m");
          agent.initial.y = optional_number(*p, "y", Sign::any, "m");
          agent.initial.phi = optional_number(*p, "phi", Sign::any, "rad");
        }
      }
      if (const Cursor* c = m->find("reference")) {
        if (const std::optional<MapView> p = r_.map(*c, kAxes)) {
          for (std::size_t axis = 0; axis < 3; ++axis) {
            if (const Cursor* a = p->find(kAxes[axis])) {
              agent.reference[axis] = read_axis(*a);
            }
          }
        }
      }
      if (const Cursor* c = m->find("neighbors")) {
        marks.neighbors = read_names(*c, "a list of agent names");
        for (const NameRef& neighbor : marks.neighbors) {
          agent.neighbors.push_back(neighbor.name);
        }
      }
      if (const Cursor* c = m->find("controller")) {
        read_controller(*c, agent.controller);
      }
      if (n) {
        agent.name = *n;
        marks.name = r_.mark(*name);
        out.scenario.agents.push_back(std::move(agent));
        out.agents.push_back(std::move(marks));
      }
    }
  }

  void read_body(const Cursor& at, BodyOverride& body) {
    const std::optional<MapView> m = r_.map(at, kBodyKeys);
    if (!m) {
      return;
    }
    if (const Cursor* c = m->find("mass")) {
      body.mass = r_.number(*c, Sign::positive, "kg");
    }
    if (const Cursor* c = m->find("inertia")) {
      body.inertia = r_.number(*c, Sign::positive, "kg m^2");
    }
  }

  void read_plant(const Cursor& at, PlantConfig& plant) {
    const std::optional<MapView> m = r_.map(at, kPlantKeys);
    if (!m) {
      return;
    }
    if (const Cursor* c = m->find("model")) {
      if (const auto model = r_.keyword(*c, kPlantModels)) {
        plant.model = *model == "table" ? PlantModel::table : PlantModel::discrete;
      }
    }
    if (const Cursor* c = m->find("substeps")) {
      plant.substeps = r_.integer(*c, kMinSubsteps, INT_MAX).value_or(plant.substeps);
    }
    if (const Cursor* c = m->find("thrusters")) {
      read_thrusters(*c, plant.thrusters);
    }
    if (const Cursor* c = m->find("disturbance")) {
      read_disturbance(*c, plant.disturbance);
    }
    if (const Cursor* c = m->find("vicon")) {
      read_vicon(*c, plant.vicon);
    }
  }

  // The list replaces the paper's layout as a whole; position and direction
  // are required since no default for them would be what the author meant.
  void read_thrusters(const Cursor& at, std::vector<ThrusterConfig>& thrusters) {
    const auto list = r_.list(at, "a list of at least 4 thrusters");
    if (!list) {
      return;
    }
    if (list->size() < kMinThrusters) {
      r_.fail(at,
              "expected at least " + std::to_string(kMinThrusters) +
                  " thrusters (on/off valves need n + 1 = 4 to positively span the wrench "
                  "space f_xb, f_yb, f_T; omit the key for the paper's six-valve layout), got " +
                  std::to_string(list->size()));
    }
    for (const Cursor& element : *list) {
      const std::optional<MapView> m = r_.map(element, kThrusterKeys);
      if (!m) {
        continue;
      }
      ThrusterConfig t;
      t.mark = r_.mark(element);
      if (const Cursor* c = m->require("position")) {
        if (const auto p = r_.numbers(*c, 2, Sign::any, "m")) {
          t.position = {(*p)[0], (*p)[1]};
        }
      }
      if (const Cursor* c = m->require("direction")) {
        if (const auto d = r_.numbers(*c, 2, Sign::any)) {
          const double length = std::hypot((*d)[0], (*d)[1]);
          if (std::abs(length - 1.0) <= kUnitTolerance) {
            t.direction = {(*d)[0] / length, (*d)[1] / length};
          } else {
            r_.fail(*c, "must be a unit vector, its length is " + show(length) +
                            " (allowed: 1 +/- " + show(kUnitTolerance) + ")");
          }
        }
      }
      if (const Cursor* c = m->find("force")) {
        t.force = r_.number(*c, Sign::positive, "N").value_or(t.force);
      }
      if (const Cursor* c = m->find("min_pulse")) {
        t.min_pulse = r_.number(*c, Sign::non_negative, "s").value_or(t.min_pulse);
      }
      thrusters.push_back(std::move(t));
    }
  }

  void read_disturbance(const Cursor& at, DisturbanceConfig& d) {
    const std::optional<MapView> m = r_.map(at, kDisturbanceKeys);
    if (!m) {
      return;
    }
    if (const Cursor* c = m->find("constant_force")) {
      if (const auto f = r_.numbers(*c, 2, Sign::any, "N")) {
        d.constant_force = {(*f)[0], (*f)[1]};
      }
    }
    if (const Cursor* c = m->find("constant_torque")) {
      d.constant_torque = r_.number(*c, Sign::any, "N m").value_or(d.constant_torque);
    }
    if (const Cursor* c = m->find("random_force")) {
      d.random_force = r_.number(*c, Sign::non_negative, "N").value_or(d.random_force);
    }
    if (const Cursor* c = m->find("thrust_error")) {
      d.thrust_error = r_.number(*c, Sign::non_negative).value_or(d.thrust_error);
    }
    if (const Cursor* c = m->find("seed")) {
      d.seed = r_.unsigned_integer(*c).value_or(d.seed);
    }
  }

  void read_vicon(const Cursor& at, ViconConfig& v) {
    const std::optional<MapView> m = r_.map(at, kViconKeys);
    if (!m) {
      return;
    }
    if (const Cursor* c = m->find("rate")) {
      v.rate = r_.number(*c, Sign::positive, "Hz").value_or(v.rate);
    }
    if (const Cursor* c = m->find("noise")) {
      v.noise = r_.vec3(*c, Sign::non_negative, "m, m, rad").value_or(v.noise);
    }
    if (const Cursor* c = m->find("dropout")) {
      if (const auto p = r_.number(*c, Sign::any)) {
        if (*p >= 0.0 && *p < 1.0) {
          v.dropout = *p;
        } else {
          r_.fail(*c, "expected a probability in [0, 1), got " + Reader::describe(c->node));
        }
      }
    }
    if (const Cursor* c = m->find("seed")) {
      v.seed = r_.unsigned_integer(*c).value_or(v.seed);
    }
  }

  /// Where an endpoint's port was given, if it was, and whether it read cleanly.
  struct EndpointRead {
    bool ok = true;
    std::optional<Cursor> port;
  };

  // Reads the keys present onto `endpoint` (its defaults stay for the others).
  EndpointRead read_endpoint(const Cursor& at, UdpEndpoint& endpoint) {
    EndpointRead read;
    const std::optional<MapView> m = r_.map(at, kEndpointKeys);
    if (!m) {
      read.ok = false;
      return read;
    }
    if (const Cursor* c = m->find("host")) {
      if (c->node.IsScalar() && is_ipv4(c->node.Scalar())) {
        endpoint.host = c->node.Scalar();
      } else {
        r_.fail(*c, "expected an IPv4 address as a dotted quad (such as 127.0.0.1), got " +
                        Reader::describe(c->node));
        read.ok = false;
      }
    }
    if (const Cursor* c = m->find("port")) {
      const auto port = r_.integer(*c, 1, 65535);
      endpoint.port = port.value_or(endpoint.port);
      read.ok = read.ok && port.has_value();
      read.port = *c;
    }
    return read;
  }

  void read_devices(const Cursor& at, ParsedScenario& out) {
    const std::optional<MapView> m = r_.map(at, kDevicesKeys);
    if (!m) {
      return;
    }
    DevicesConfig& devices = out.scenario.devices;
    EndpointRead plant;
    EndpointRead sensor;
    if (const Cursor* c = m->find("plant")) {
      plant = read_endpoint(*c, devices.plant);
    }
    if (const Cursor* c = m->find("sensor_gateway")) {
      sensor = read_endpoint(*c, devices.sensor_gateway);
    }
    // Both processes receive on their port: on one host they cannot share it.
    // The defaults differ, so at least one of the two ports was given.
    if (plant.ok && sensor.ok && devices.plant.host == devices.sensor_gateway.host &&
        devices.plant.port == devices.sensor_gateway.port && (plant.port || sensor.port)) {
      const bool at_sensor = sensor.port.has_value();
      const Cursor& here = at_sensor ? *sensor.port : *plant.port;
      const std::optional<Cursor>& other_port = at_sensor ? plant.port : sensor.port;
      const std::string other = at_sensor ? "devices.plant.port" : "devices.sensor_gateway.port";
      const std::string other_where =
          other_port ? other + " (line " + std::to_string(r_.mark(*other_port).line) + ")"
                     : "the default " + other;
      r_.fail(here, "port " + std::to_string(devices.plant.port) + " is also " + other_where +
                        " on the same host " + devices.plant.host +
                        "; the plant and the sensor gateway need different ports when their "
                        "hosts are equal");
    }
    if (const Cursor* c = m->find("fail_safe_steps")) {
      devices.fail_safe_steps = r_.integer(*c, 1, INT_MAX).value_or(devices.fail_safe_steps);
    }
    if (const Cursor* c = m->find("resend_timeout")) {
      devices.resend_timeout = r_.number(*c, Sign::positive, "s").value_or(devices.resend_timeout);
    }
    if (const Cursor* c = m->find("actuator_gateways")) {
      out.devices.gateways_given = true;
      out.devices.gateways = r_.mark(*m->find_key("actuator_gateways"));
      read_gateways(*c, out);
    }
  }

  // Every gateway that is a map is kept, even with a bad name, so that its
  // agents do not also show up as missing from every gateway.
  void read_gateways(const Cursor& at, ParsedScenario& out) {
    const auto list = r_.list(at, "a list of actuator gateways");
    if (!list) {
      return;
    }
    for (const Cursor& element : *list) {
      const std::optional<MapView> m = r_.map(element, kGatewayKeys);
      if (!m) {
        continue;
      }
      ActuatorGatewayConfig gateway;
      GatewayMarks marks;
      gateway.mark = r_.mark(element);
      if (const Cursor* name = m->require("name")) {
        if (const auto n = r_.name(*name)) {
          gateway.name = *n;
          marks.name = r_.mark(*name);
          marks.name_ok = true;
        }
      }
      if (const Cursor* c = m->require("agents")) {
        if (c->node.IsSequence() && c->node.size() == 0) {
          r_.fail(*c, "expected a non-empty list of agent names, got an empty list");
        }
        marks.agents = read_names(*c, "a non-empty list of agent names");
        for (const NameRef& agent : marks.agents) {
          gateway.agents.push_back(agent.name);
        }
      }
      out.scenario.devices.actuator_gateways.push_back(std::move(gateway));
      out.devices.actuator_gateways.push_back(std::move(marks));
    }
  }

  Reader& r_;
  std::optional<double> T_;            // sample time, when valid
  std::optional<Cursor> sample_time_;  // where it was given
  bool q_given_ = false;
};

}  // namespace

ParsedScenario parse_scenario(Reader& reader, const Cursor& root, const std::string& default_name) {
  return Parser(reader).run(root, default_name);
}

}  // namespace smcpc::config::detail
