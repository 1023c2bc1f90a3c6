#pragma once
// Every key of the scenario file, declared once: path, type, unit, default,
// range or allowed values, meaning. The parser takes its key lists, allowed
// values, ranges and requiredness from here, the structs in scenario.hpp take
// their defaults from here (schema_default_*), and docs/configuration.md and
// `smcpc schema --json` are generated from here. Keys may be added, never
// renamed (the file format is a public interface).
//
// The rows are in file order: a map's keys are listed, and reported in
// messages, in the order of its rows. After changing a row, regenerate the
// page: cmake --build <build dir> --target update-config-doc.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "smcpc/bus/topics.hpp"
#include "smcpc/config/schema_entry.hpp"

namespace smcpc::config {

/// The process kinds `smcpc launch` derives from a scenario (launch.restart keys).
inline constexpr std::string_view kProcessKinds[] = {"plant", "sensor-gateway", "actuator-gateway",
                                                     "cloud-node", "recorder"};

/// The allowed values of keyword keys. Where a keyword selects an enum, the
/// enum's enumerators are in the same order (checked in parse.cpp).
namespace schema_values {
inline constexpr std::string_view kClocks[] = {"lockstep", "realtime"};
inline constexpr std::string_view kVendors[] = {"inprocess", "fastdds", "cyclonedds"};
// A separate process cannot join the in-process bus.
inline constexpr std::string_view kProcessVendors[] = {"fastdds", "cyclonedds"};
// The bus's one list of topics (transport.qos.topics keys).
inline constexpr const auto& kTopics = bus::kTopicKeys;
inline constexpr std::string_view kObserverKinds[] = {"kalman", "poles"};
inline constexpr std::string_view kPlantModels[] = {"discrete", "table"};
inline constexpr std::string_view kPolicies[] = {"never", "on-failure"};
inline constexpr std::string_view kAxes[] = {"x", "y", "phi"};
inline constexpr std::string_view kAuto[] = {"auto"};
inline constexpr std::string_view kCommandTails[] = {"hold", "predicted"};
// What an impairment applies to (network.impairments[].flow).
inline constexpr std::string_view kFlows[] = {"pose", "prediction", "command", "any"};
// Where a run's DDS traffic goes (transport.network).
inline constexpr std::string_view kNetworks[] = {"loopback", "lan"};
}  // namespace schema_values

/// How far a thruster direction's length may be from 1 (it is then normalised,
/// since lib/devices requires unit length to 1e-9); the row below says 1e-6.
inline constexpr double kUnitVectorTolerance = 1e-6;

namespace schema_rows {
namespace v = schema_values;

// clang-format off
inline constexpr SchemaEntry kRows[] = {
  text("name", "the run's name (logs, summary.json)")
      .defaults_to("the file name without extension"),

  section("timing", "the clock of the run").make_required(),
  number("timing.sample_time", "s", kPositive, 0.2, "T, the control period"),
  number("timing.duration", "s", kPositive, "length of the run").make_required()
      .also("a whole multiple of sample_time; the run has duration / T steps"),
  keyword("timing.clock", v::kClocks, "lockstep",
          "lockstep: every process waits for step k; realtime: steps follow the wall clock "
          "(for the distributed launch; simulate always runs lockstep)"),

  section("transport", "the bus between the processes"),
  keyword("transport.vendor", v::kVendors, "inprocess",
          "the bus implementation (simulate always uses the in-process bus)"),
  integer("transport.domain_id", "", 0, 232, 0, "DDS domain (ports 7400 + 250 d)"),
  name("transport.run_id",
       "the run's identity on its DDS domain: a process uses only the samples of its own run")
      .defaults_to("smcpc launch makes one per launch; when hosts places processes on other "
                   "hosts, one from the scenario file's bytes, the same on every host")
      .also("at most 64 characters"),
  keyword("transport.network", v::kNetworks, "loopback",
          "loopback: DDS stays on this machine; lan: DDS uses one network interface, to reach "
          "processes on other hosts"),
  host("transport.interface", "lan: the interface DDS sends and listens on, by name or by "
                              "IPv4 address (--set it per host where they differ)")
      .defaults_to("the interface of the default route"),
  addresses("transport.peers",
            "lan: discover the other hosts by unicast to these addresses instead of by "
            "multicast (cloud networks rarely carry multicast)")
      .defaults_to("none: multicast discovery"),
  section("transport.security", "DDS Security: every process authenticates with its own "
                                "certificate, may publish and subscribe only what its signed "
                                "permissions grant, and every sample is encrypted "
                                "(docs/security.md)").defaults_to("none: plain DDS"),
  text("transport.security.dir", "the directory `smcpc security init` made for this scenario "
                                 "(a slot per process)").make_required()
      .also("relative to the scenario file's directory; one vendor for every process; "
            "transport.domain_id at most 230"),
  section("transport.qos", "DDS quality of service of every topic"),
  integer("transport.qos.depth", "samples", 1, 100000, 16,
          "keep-last history depth of every topic"),
  number("transport.qos.heartbeat", "s", kPositive, 0.05,
         "Fast DDS reliable-writer heartbeat period (a lost sample is repaired within it)"),
  section("transport.qos.topics", "per-topic overrides of transport.qos"),
  section("transport.qos.topics.<topic>", "one topic's QoS where it differs")
      .for_keys(v::kTopics),
  integer("transport.qos.topics.<topic>.depth", "samples", 1, 100000,
          "keep-last history depth of that topic")
      .defaults_to("transport.qos.depth; truth: the run's steps + 1 (at most 100000), so that "
                   "a truth sample lost on the wire is still there to be repaired"),
  boolean("transport.qos.topics.<topic>.reliable", true, "false: best effort for that topic"),

  list("clouds", 1, "the cloud nodes; each runs the controllers of its agents").make_required(),
  name("clouds[].name", "the node's name").make_required().also("unique"),
  steps("clouds[].intra_delay", "d_ij between controllers on this node").make_required(),
  names("clouds[].agents", "the agents whose controllers run here").make_required()
      .also("every agent on exactly one cloud"),

  list("links", 0, "the network delays between cloud nodes").defaults_to("none"),
  names("links[].clouds", "the two nodes").make_required().with_count(2)
      .also("two different clouds, each pair at most once"),
  steps("links[].delay",
        "n_ij between the two nodes; required between clouds whose agents are neighbours")
      .make_required(),

  section("controller", "every agent's controller, unless agents[].controller overrides"),
  numbers("controller.q", 3, "1/s", kPositive, {0.02, 0.02, 0.3}, "reaching-law gain")
      .also("1 - qT > 0 on every axis"),
  numbers("controller.c", 3, "1/s", kPositive, {0.15, 0.15, 0.2}, "sliding-surface slope"),
  numbers("controller.eps", 3, "m/s^2, m/s^2, rad/s^2", kPositive, {0.005, 0.005, 0.01},
          "switching gain"),
  numbers("controller.zeta", 3, "m/s, m/s, rad/s", kPositive, "switching band")
      .or_keyword(v::kAuto).defaults_to("auto: eps T / (1 - qT)"),
  section("controller.horizon", "the prediction horizons"),
  integer("controller.horizon.Nu", "steps", 0, kNoMaximum, 2, "control horizon N_u"),
  integer("controller.horizon.Ny", "steps", 1, kNoMaximum, 3, "output horizon N_y"),
  numbers("controller.W_neighbor", 3, "", kNonNegative, {30, 20, 0.2},
          "diagonal of W_ij (one weight for every neighbour)"),
  numbers("controller.W_self", 3, "", kPositive, {1, 1, 1}, "diagonal of W_i"),
  section("controller.observer", "the state observer"),
  keyword("controller.observer.kind", v::kObserverKinds, "kalman",
          "kalman: steady-state Kalman gain; poles: placed poles"),
  numbers("controller.observer.process_noise", 3, "N, N, N m", kPositive, {0.02, 0.02, 0.002},
          "std. dev. of a force/torque disturbance through B (kalman)"),
  numbers("controller.observer.measurement_noise", 3, "m, m, rad", kPositive,
          {0.001, 0.001, 0.002}, "std. dev. of the pose measurement (kalman)"),
  numbers("controller.observer.poles", 2, "", Interval{-1.0, 1.0, false, false}, {0.5, 0.5, 0},
          "two real poles of A - L C per axis (poles)"),
  boolean("controller.prediction", true,
          "false: the uncompensated baseline, plain SMC that treats y(k-s) as y(k) and its "
          "command as applied at once"),
  boolean("controller.cooperation", true, "false: C-hat = 0"),
  boolean("controller.saturation", false,
          "true: clamp every element of U-hat to the body-frame box |f_xb| <= 0.5 N, "
          "|f_yb| <= 0.25 N, |f_T| <= 0.075 N m, rotated by the predicted attitude phi-hat(k+a)"),
  keyword("controller.command_tail", v::kCommandTails, "hold",
          "what a published command carries after its first element, which an actuator applies "
          "only while newer commands are late or lost: hold: the first element again; "
          "predicted: U-hat's later elements as eq. 38 computes them (their switching terms "
          "alternate in sign, S_gn, and drive the agent off its reference when applied)"),
  integer("controller.neighbor_timeout", "steps", 1, 1000000, 5,
          "a neighbour whose newest prediction is more than this many steps older than the one "
          "due, or no longer covers the rows this agent reads, drops out of the cooperative "
          "term (W_ij = 0) until a usable one arrives"),

  list("agents", 1, "the ABSs (air-bearing spacecraft simulators)").make_required(),
  name("agents[].name", "the agent's name").make_required().also("unique"),
  number("agents[].mass", "kg", kPositive,
         "the controller's model, and the plant's unless agents[].plant overrides")
      .make_required(),
  number("agents[].inertia", "kg m^2", kPositive, "as agents[].mass").make_required(),
  section("agents[].plant",
          "the true body on the table where it differs from the controller's model "
          "(plant.model: table)"),
  number("agents[].plant.mass", "kg", kPositive, "the true mass").defaults_to("agents[].mass"),
  number("agents[].plant.inertia", "kg m^2", kPositive, "the true inertia")
      .defaults_to("agents[].inertia"),
  section("agents[].board",
          "this ABS's own valve board (a real USR-C322): the actuator gateway sends its frames "
          "there, and the simulated table leaves its valves closed")
      .defaults_to("devices.plant").also("host and port both given"),
  address("agents[].board.host", "", "the board's address"),
  integer("agents[].board.port", "", 1, 65535, "the board's UDP port"),
  steps("agents[].sensor_delay", "s_i").make_required(),
  steps("agents[].actuator_delay", "a_i").make_required(),
  section("agents[].initial", "where the agent rests before t = 0"),
  number("agents[].initial.x", "m", kAnyNumber, 0.0, "initial x"),
  number("agents[].initial.y", "m", kAnyNumber, 0.0, "initial y"),
  number("agents[].initial.phi", "rad", kAnyNumber, 0.0, "initial attitude"),
  section("agents[].reference",
          "the reference per axis; its first and second derivatives feed the law's "
          "feed-forward exactly"),
  section("agents[].reference.<axis>", "one axis's reference, in that axis's unit (m, m, rad)")
      .for_keys(v::kAxes).defaults_to("{constant: 0}").also("exactly one of the shapes below"),
  number("agents[].reference.<axis>.constant", "", kAnyNumber, "the value"),
  section("agents[].reference.<axis>.ramp",
          "start + rate t for t < until, then start + rate until"),
  number("agents[].reference.<axis>.ramp.start", "", kAnyNumber, 0.0, "value at t = 0"),
  number("agents[].reference.<axis>.ramp.rate", "", kAnyNumber, "slope per second")
      .make_required(),
  number("agents[].reference.<axis>.ramp.until", "s", kNonNegative, "end of the slope")
      .make_required(),
  section("agents[].reference.<axis>.step", "before for t < at, after from t >= at"),
  number("agents[].reference.<axis>.step.before", "", kAnyNumber, 0.0, "value before the step"),
  number("agents[].reference.<axis>.step.after", "", kAnyNumber, "value after the step")
      .make_required(),
  number("agents[].reference.<axis>.step.at", "s", kAnyNumber, "time of the step")
      .make_required(),
  section("agents[].reference.<axis>.sine",
          "offset + amplitude sin(2 pi t / period + phase)"),
  number("agents[].reference.<axis>.sine.offset", "", kAnyNumber, 0.0, "mean value"),
  number("agents[].reference.<axis>.sine.amplitude", "", kAnyNumber, 0.0, "amplitude"),
  number("agents[].reference.<axis>.sine.period", "s", kPositive, "period").make_required(),
  number("agents[].reference.<axis>.sine.phase", "rad", kAnyNumber, 0.0, "phase at t = 0"),
  names("agents[].neighbors", "the agents whose predictions this one uses").defaults_to("[]")
      .also("not itself, no repeats"),
  section("agents[].controller", "any controller key, overriding the defaults key by key")
      .keys_of("controller"),

  section("plant", "the simulated table"),
  keyword("plant.model", v::kPlantModels, "discrete",
          "discrete: the exact discrete model of section 3.3 (equivalence checks); table: "
          "rigid-body physics with the valves as pulses (lib/devices)"),
  integer("plant.substeps", "", 10, kNoMaximum, 10, "RK4 sub-steps per sample period"),
  list("plant.thrusters", 4, "the valves of every ABS, replacing the whole layout")
      .defaults_to("the paper's six valves (Fig. 4, Table 1)")
      .also("whether they positively span (f_xb, f_yb, f_T), and the cap of 16, are checked "
            "when the plant is built (lib/devices validate_layout)"),
  numbers("plant.thrusters[].position", 2, "m", kAnyNumber, "body frame, the nozzle")
      .make_required(),
  numbers("plant.thrusters[].direction", 2, "", kAnyNumber,
          "body frame, the force on the body").make_required()
      .also("a unit vector: length within 1e-6 of 1, then normalised"),
  number("plant.thrusters[].force", "N", kPositive, 0.25, "thrust when open"),
  number("plant.thrusters[].min_pulse", "s", kNonNegative, 0.005, "shortest opening"),
  section("plant.disturbance", "seeded disturbances of the table physics; all off by default"),
  numbers("plant.disturbance.constant_force", 2, "N", kAnyNumber, {0, 0, 0},
          "inertial frame (a tilted table)"),
  number("plant.disturbance.constant_torque", "N m", kAnyNumber, 0.0, "about Z"),
  number("plant.disturbance.random_force", "N", kNonNegative, 0.0,
         "std. dev. of an inertial force held over each sample period (dust)"),
  number("plant.disturbance.thrust_error", "", kNonNegative, 0.0,
         "std. dev. of each valve's relative thrust error, drawn once per run"),
  seed("plant.disturbance.seed", 1, "seed of the disturbances"),
  section("plant.vicon", "the motion-capture model: what the relay sends to the sensor gateway"),
  number("plant.vicon.rate", "Hz", kPositive, 100.0, "motion-capture frame rate"),
  numbers("plant.vicon.noise", 3, "m, m, rad", kNonNegative, {0, 0, 0},
          "std. dev. of each captured pose"),
  number("plant.vicon.dropout", "", Interval{0.0, 1.0, true, false}, 0.0,
         "probability of an occluded (lost) frame"),
  seed("plant.vicon.seed", 2, "seed of the noise and dropouts"),

  section("devices", "the UDP devices: valve boards, VICON relay, gateways"),
  section("devices.plant", "where the boards receive valve frames"),
  address("devices.plant.host", "127.0.0.1", "the boards' address"),
  integer("devices.plant.port", "", 1, 65535, 47100, "the boards' UDP port"),
  section("devices.sensor_gateway", "where the VICON relay sends pose frames"),
  address("devices.sensor_gateway.host", "127.0.0.1", "the sensor gateway's address"),
  integer("devices.sensor_gateway.port", "", 1, 65535, 47101, "the sensor gateway's UDP port")
      .also("not devices.plant.port when the two hosts are equal"),
  integer("devices.fail_safe_steps", "steps", 1, kNoMaximum, 3,
          "steps without a fresh command after which a gateway closes every valve"),
  number("devices.resend_timeout", "s", kPositive, 0.02,
         "lockstep only: resend an unacknowledged frame after this long"),
  text("devices.keys", "a file of one HMAC-SHA256 key per agent (`smcpc security init` makes "
                       "one): every device frame then carries the HMAC of its bytes, and a frame "
                       "without a valid one is dropped (bad_mac)")
      .defaults_to("none: device frames are not authenticated")
      .also("relative to the scenario file's directory; a key for every agent"),
  list("devices.actuator_gateways", 0, "the actuator-gateway processes and the boards they drive")
      .defaults_to("one per agent, named after it")
      .also("when given, every agent on exactly one gateway"),
  name("devices.actuator_gateways[].name", "the gateway's name").make_required().also("unique"),
  names("devices.actuator_gateways[].agents", "the agents whose boards this gateway drives")
      .make_required().also("non-empty"),

  section("network",
          "what the network does to the samples between the processes: seeded loss and "
          "varying delay, the same in simulate and launch").defaults_to("a perfect network"),
  seed("network.seed", 1, "seed of every loss and delay decision"),
  list("network.impairments", 0,
       "every entry whose filters match a sample applies to it: lost if any entry loses it, "
       "the extra delays of the entries add").defaults_to("none"),
  keyword("network.impairments[].flow", v::kFlows, "any",
          "pose: sensor gateway to controller (s_i); prediction: controller to controller "
          "(c_ij); command: controller to actuator (a_i); any: all three"),
  names("network.impairments[].from",
        "the agents the sample is about (pose, command) or sent by (prediction)")
      .defaults_to("every agent"),
  names("network.impairments[].to", "the receiving agents of a prediction")
      .defaults_to("every agent").also("flow: prediction only"),
  number("network.impairments[].loss", "", Interval{0.0, 1.0, true, true}, 0.0,
         "probability that a sample never arrives (1: none arrives)"),
  number("network.impairments[].burst", "samples", Interval{1.0, kInfinity, true, false}, 1.0,
         "mean length of a run of lost samples; 1: independent losses, > 1: a two-state "
         "Gilbert-Elliott chain with the same long-run loss")
      .also("loss <= burst / (burst + 1) when burst > 1 and loss < 1"),
  numbers("network.impairments[].extra_delay", 2, "steps", kNonNegative, {0, 0, 0},
          "[min, max]: drawn per sample, uniform, added to the link's fixed delay")
      .also("two integers, min <= max"),

  section("hosts", "where each process runs"),
  host("hosts.<process>",
       "the host `smcpc launch --host` starts that process on; processes: each cloud, each "
       "actuator gateway, plant, sensor-gateway, recorder").defaults_to("localhost"),

  section("launch", "how `smcpc launch` supervises the processes"),
  section("launch.vendors", "per-process DDS vendors (mixed vendors)"),
  keyword("launch.vendors.<process>", v::kProcessVendors, "",
          "the vendor of that process only").defaults_to("transport.vendor"),
  section("launch.restart", "what happens when a process exits or dies on its own"),
  keyword_or_map("launch.restart.<kind>", v::kPolicies, "never",
                 "never: the run fails with it; on-failure: restarted after a non-zero exit or "
                 "a crash")
      .for_keys(kProcessKinds).also("on-failure needs timing.clock: realtime"),
  keyword("launch.restart.<kind>.policy", v::kPolicies, "", "as launch.restart.<kind>")
      .make_required(),
  integer("launch.restart.<kind>.retries", "", 0, 1000, 3, "restarts at most (on-failure)"),
  number("launch.restart.<kind>.backoff", "s", kPositive, 0.5,
         "before the first restart; doubled for each further one, at most 30 s"),
  number("launch.grace_period", "s", kPositive, 5.0,
         "from SIGTERM to SIGKILL when the launcher stops its children; also how long the "
         "others may run on once the recorder has every step"),
  number("launch.start_timeout", "s", kPositive, 60.0,
         "a process fails when its DDS peers have not all matched and said ready by then"),
  number("launch.wait_report", "s", kPositive, 5.0,
         "a lockstep wait (or the start barrier) this long logs what it is waiting for"),
  number("launch.look_for_runs", "s", kNonNegative, 1.0,
         "how long smcpc launch listens for other live runs on the DDS domain before it "
         "starts (it names them, and this run stays apart from them); 0: it does not look"),
};
// clang-format on

}  // namespace schema_rows

inline constexpr std::span<const SchemaEntry> kSchemaRows = schema_rows::kRows;

/// The top level: a map without a row of its own (empty path).
inline constexpr SchemaEntry kSchemaRoot{};

/// The row of `path`; in a constant expression, a path that is not in the
/// table does not compile.
constexpr const SchemaEntry& find_schema_row(std::string_view path) {
  for (const SchemaEntry& e : kSchemaRows) {
    if (e.path == path) {
      return e;
    }
  }
  throw "no such key in the schema table";
}

/// The row of `path`; a path that is not in the table does not compile.
consteval const SchemaEntry& schema_at(std::string_view path) {
  return find_schema_row(path);
}

consteval double schema_default_number(std::string_view path) {
  const SchemaEntry& e = schema_at(path);
  if (!e.has_value || e.type != KeyType::number) throw "not a number with a default";
  return e.value[0];
}

consteval int schema_default_int(std::string_view path) {
  const SchemaEntry& e = schema_at(path);
  if (!e.has_value || e.type != KeyType::integer) throw "not an integer with a default";
  return static_cast<int>(e.value[0]);
}

consteval std::uint64_t schema_default_seed(std::string_view path) {
  const SchemaEntry& e = schema_at(path);
  if (!e.has_value || e.type != KeyType::seed) throw "not a seed";
  return static_cast<std::uint64_t>(e.value[0]);
}

consteval bool schema_default_bool(std::string_view path) {
  const SchemaEntry& e = schema_at(path);
  if (e.type != KeyType::boolean) throw "not a boolean";
  return e.default_text == "true";
}

template <std::size_t N>
consteval std::array<double, N> schema_default_numbers(std::string_view path) {
  const SchemaEntry& e = find_schema_row(path);
  if (!e.has_value || e.type != KeyType::numbers || e.count != N) throw "not N numbers";
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = e.value[i];
  return out;
}

/// A keyword's or address's default as text.
consteval std::string_view schema_default_string(std::string_view path) {
  const SchemaEntry& e = schema_at(path);
  if (e.type != KeyType::keyword && e.type != KeyType::keyword_or_map && e.type != KeyType::address)
    throw "not a keyword or address";
  return e.default_text;
}

/// Whether enumerator `e` is `word` in the keyword row's values: an enum read
/// from a keyword follows the row's values position for position.
template <typename Enum>
consteval bool schema_enum_is(std::string_view path, Enum e, std::string_view word) {
  const SchemaEntry& row = find_schema_row(path);
  const auto i = static_cast<std::size_t>(e);
  return i < row.values.size() && row.values[i] == word;
}

/// A keyword's default as the enumerator in the same position of `values`.
template <typename Enum>
consteval Enum schema_default_enum(std::string_view path) {
  const SchemaEntry& e = find_schema_row(path);
  for (std::size_t i = 0; i < e.values.size(); ++i) {
    if (e.values[i] == e.default_text) return static_cast<Enum>(i);
  }
  throw "the default is not one of the values";
}

}  // namespace smcpc::config
