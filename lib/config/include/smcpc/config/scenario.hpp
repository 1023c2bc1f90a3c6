#pragma once
// The scenario file as plain typed structs: one YAML file describes a whole run
// (timing, transport, cloud placement, controller tuning, agents). Each key's
// unit, range and default are declared once, in schema_table.hpp (generated
// into docs/configuration.md); the defaults below are taken from there, and
// the comments name the key. Everything here is validated by load_scenario()
// before it is returned.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smcpc/config/schema_table.hpp"
#include "smcpc/control/reference.hpp"

namespace smcpc::config {

/// A position in a source: 1-based line and column. `source` is the file path,
/// or "--set <key>=<value>" for a command-line override.
struct SourceMark {
  std::string source;
  int line = 0;
  int column = 0;
};

using Vec3 = std::array<double, 3>;  ///< one value per axis: x, y, phi

// Enums read from a keyword list their enumerators in the order of the
// row's values (checked where they are parsed).
enum class Clock { lockstep, realtime };
enum class Network { loopback, lan };

struct Timing {
  double sample_time = schema_default_number("timing.sample_time");  ///< T
  double duration = 0.0;  ///< timing.duration (required); round(duration / T) steps
  Clock clock = schema_default_enum<Clock>("timing.clock");
  long steps() const;  ///< number of control steps in the run
};

/// QoS of one topic where it differs from transport.qos (unset: inherit).
struct TopicQosConfig {
  std::optional<int> depth;      ///< transport.qos.topics.<topic>.depth
  std::optional<bool> reliable;  ///< transport.qos.topics.<topic>.reliable
};

struct QosConfig {
  int depth = schema_default_int("transport.qos.depth");
  double heartbeat = schema_default_number("transport.qos.heartbeat");
  /// Per-topic overrides by topic key (schema_values::kTopics).
  std::map<std::string, TopicQosConfig> topics;
};

/// transport.run_id's longest (the status topic's string<64>).
inline constexpr std::size_t kMaxRunIdLength = 64;

struct Transport {
  std::string vendor{schema_default_string("transport.vendor")};
  int domain_id = schema_default_int("transport.domain_id");
  /// Empty: none given (smcpc launch makes one; see transport.run_id).
  std::string run_id;
  /// transport.network: lan makes DDS use `interface` (empty: the default
  /// route's) and, with `peers`, unicast discovery.
  Network network = schema_default_enum<Network>("transport.network");
  std::string interface;
  std::vector<std::string> peers;
  SourceMark interface_mark;  ///< where transport.interface was given, if it was
  /// transport.security.dir as written (empty: no DDS Security); relative to
  /// the scenario file's directory (security_dir() resolves it).
  std::string security_dir;
  SourceMark security_mark;  ///< where transport.security was given, if it was
  QosConfig qos;
};

struct Cloud {
  std::string name;
  int intra_delay = 0;  ///< d_ij [steps] between controllers on this node
  std::vector<std::string> agents;
  SourceMark mark;
};

struct Link {
  std::array<std::string, 2> clouds;
  int delay = 0;  ///< n_ij [steps] between controllers on these two nodes
  SourceMark mark;
};

enum class ObserverKind { kalman, poles };

/// controller.command_tail: the elements after the first of a published command.
enum class CommandTail { hold, predicted };

struct ObserverConfig {
  ObserverKind kind = schema_default_enum<ObserverKind>("controller.observer.kind");
  Vec3 process_noise = schema_default_numbers<3>("controller.observer.process_noise");
  Vec3 measurement_noise = schema_default_numbers<3>("controller.observer.measurement_noise");
  std::array<double, 2> poles = schema_default_numbers<2>("controller.observer.poles");
};

/// controller, and agents[].controller merged onto it key by key.
struct ControllerConfig {
  Vec3 q = schema_default_numbers<3>("controller.q");
  Vec3 c = schema_default_numbers<3>("controller.c");
  Vec3 eps = schema_default_numbers<3>("controller.eps");
  std::optional<Vec3> zeta;  ///< empty = auto: eps T / (1 - qT)
  int Nu = schema_default_int("controller.horizon.Nu");
  int Ny = schema_default_int("controller.horizon.Ny");
  Vec3 W_neighbor = schema_default_numbers<3>("controller.W_neighbor");
  Vec3 W_self = schema_default_numbers<3>("controller.W_self");
  ObserverConfig observer;
  bool prediction = schema_default_bool("controller.prediction");
  bool cooperation = schema_default_bool("controller.cooperation");
  bool saturation = schema_default_bool("controller.saturation");
  CommandTail command_tail = schema_default_enum<CommandTail>("controller.command_tail");
  /// controller.neighbor_timeout [steps].
  int neighbor_timeout = schema_default_int("controller.neighbor_timeout");
};

/// agents[].initial.
struct Pose {
  double x = schema_default_number("agents[].initial.x");
  double y = schema_default_number("agents[].initial.y");
  double phi = schema_default_number("agents[].initial.phi");
};

/// A UDP address (devices.plant, devices.sensor_gateway, agents[].board).
struct UdpEndpoint {
  std::string host{schema_default_string("devices.plant.host")};
  int port = 0;
};

/// agents[].plant: the true body where it differs from the controller's model
/// (plant.model: table only); unset: the agent's mass / inertia.
struct BodyOverride {
  std::optional<double> mass;
  std::optional<double> inertia;
};

struct Agent {
  std::string name;
  double mass = 0.0;     ///< agents[].mass (required)
  double inertia = 0.0;  ///< agents[].inertia (required)
  BodyOverride plant;
  /// agents[].board: this ABS's valve board when it is not the simulated
  /// table (devices.plant): a real USR-C322 has an address of its own.
  std::optional<UdpEndpoint> board;
  int sensor_delay = 0;    ///< s_i, agents[].sensor_delay (required)
  int actuator_delay = 0;  ///< a_i, agents[].actuator_delay (required)
  Pose initial;
  control::AgentReference reference;
  std::vector<std::string> neighbors;  ///< agents whose predictions this one uses
  ControllerConfig controller;         ///< defaults merged with agents[].controller
  SourceMark mark;
};

/// One valve of an ABS (plant.thrusters replaces the paper's layout).
/// plant.thrusters[]: one valve of an ABS (the list replaces the paper's layout).
struct ThrusterConfig {
  std::array<double, 2> position{0.0, 0.0};  ///< required, body frame
  /// Required. Unit vector, body frame, force on the body: the file's may be
  /// off by kUnitVectorTolerance in length and is stored normalised.
  std::array<double, 2> direction{1.0, 0.0};
  double force = schema_default_number("plant.thrusters[].force");
  double min_pulse = schema_default_number("plant.thrusters[].min_pulse");
  SourceMark mark;
};

/// plant.disturbance: seeded disturbances of the table physics.
struct DisturbanceConfig {
  std::array<double, 2> constant_force =
      schema_default_numbers<2>("plant.disturbance.constant_force");
  double constant_torque = schema_default_number("plant.disturbance.constant_torque");
  double random_force = schema_default_number("plant.disturbance.random_force");
  double thrust_error = schema_default_number("plant.disturbance.thrust_error");
  std::uint64_t seed = schema_default_seed("plant.disturbance.seed");
};

/// plant.vicon: the motion-capture model, what the relay sends to the sensor gateway.
struct ViconConfig {
  double rate = schema_default_number("plant.vicon.rate");
  Vec3 noise = schema_default_numbers<3>("plant.vicon.noise");
  double dropout = schema_default_number("plant.vicon.dropout");
  std::uint64_t seed = schema_default_seed("plant.vicon.seed");
};

enum class PlantModel {
  discrete,  ///< the exact discrete model of section 3.3 (equivalence checks)
  table,     ///< rigid-body physics with valves as pulses (lib/devices)
};

struct PlantConfig {
  PlantModel model = schema_default_enum<PlantModel>("plant.model");
  int substeps = schema_default_int("plant.substeps");
  /// Empty: the paper's six-valve layout; else at least 4. Whether they
  /// positively span the wrench space is not checked here (lib/config does
  /// not depend on lib/devices): call devices::validate_layout.
  std::vector<ThrusterConfig> thrusters;
  DisturbanceConfig disturbance;
  ViconConfig vicon;
};

/// One actuator-gateway process and the boards (agents) it drives.
struct ActuatorGatewayConfig {
  std::string name;
  std::vector<std::string> agents;
  SourceMark mark;
};

struct DevicesConfig {
  /// The boards: valve frames go here.
  UdpEndpoint plant{std::string(schema_default_string("devices.plant.host")),
                    schema_default_int("devices.plant.port")};
  /// The relay sends pose frames here.
  UdpEndpoint sensor_gateway{std::string(schema_default_string("devices.sensor_gateway.host")),
                             schema_default_int("devices.sensor_gateway.port")};
  int fail_safe_steps = schema_default_int("devices.fail_safe_steps");
  double resend_timeout = schema_default_number("devices.resend_timeout");
  /// devices.keys as written (empty: frames not authenticated); relative to
  /// the scenario file's directory.
  std::string keys;
  SourceMark keys_mark;  ///< where devices.keys was given, if it was
  /// Empty: one gateway per agent, named after it. Given: every agent on
  /// exactly one, names unique (validated).
  std::vector<ActuatorGatewayConfig> actuator_gateways;
};

/// network.impairments[].flow; the order of schema_values::kFlows.
enum class Flow { pose, prediction, command, any };

/// One entry of network.impairments (validated: names resolve, `to` only on
/// predictions, extra_delay[0] <= extra_delay[1], the burst reachable).
struct ImpairmentConfig {
  Flow flow = schema_default_enum<Flow>("network.impairments[].flow");
  std::vector<std::string> from;  ///< agent names; empty: every agent
  std::vector<std::string> to;    ///< agent names (prediction); empty: every agent
  double loss = schema_default_number("network.impairments[].loss");
  double burst = schema_default_number("network.impairments[].burst");
  std::array<int, 2> extra_delay{0, 0};  ///< [min, max] steps
  SourceMark mark;
};

/// How many steps a lossy prediction link adds to the sender's rows, so that
/// a reader can bridge that many lost predictions in a row with an older one
/// before the sender drops out of its cooperative term (docs/network.md).
inline constexpr int kLossBridgeSteps = 3;

/// network: seeded impairments of the links between the processes.
struct NetworkConfig {
  std::uint64_t seed = schema_default_seed("network.seed");
  std::vector<ImpairmentConfig> impairments;
  /// An upper bound, over every prediction link, of the steps by which a
  /// prediction used can be older than the one due: the extra delays of the
  /// entries that can match a prediction, plus kLossBridgeSteps if one of
  /// them loses some.
  int prediction_slack() const;
};

/// How `smcpc launch` treats a process that exits or dies on its own.
enum class RestartPolicy {
  never,       ///< the run fails with it
  on_failure,  ///< restarted after a non-zero exit or a crash, up to `retries` times
};

/// launch.restart.<kind>.
struct RestartConfig {
  RestartPolicy policy = schema_default_enum<RestartPolicy>("launch.restart.<kind>");
  int retries = schema_default_int("launch.restart.<kind>.retries");
  double backoff = schema_default_number("launch.restart.<kind>.backoff");
};

/// `hosts:` and `launch:`: where each process of the topology runs and how the
/// launcher supervises it. Process names: each cloud's name, each actuator
/// gateway's name (an agent's name when devices.actuator_gateways is empty),
/// "plant", "sensor-gateway" and "recorder".
struct LaunchConfig {
  std::map<std::string, std::string> hosts;      ///< process name -> host; unset: localhost
  std::map<std::string, std::string> vendors;    ///< process name -> vendor; unset: transport's
  std::map<std::string, RestartConfig> restart;  ///< process kind (kProcessKinds) -> policy
  double grace_period = schema_default_number("launch.grace_period");
  double start_timeout = schema_default_number("launch.start_timeout");
  double wait_report = schema_default_number("launch.wait_report");
  double look_for_runs = schema_default_number("launch.look_for_runs");
};

struct Scenario {
  std::string name;
  std::string source;  ///< the file it was loaded from
  Timing timing;
  Transport transport;
  std::vector<Cloud> clouds;
  std::vector<Link> links;
  std::vector<Agent> agents;
  PlantConfig plant;
  DevicesConfig devices;
  NetworkConfig network;
  LaunchConfig launch;

  /// Index of an agent by name, or -1.
  int agent_index(const std::string& agent_name) const;
  /// Index of the cloud that hosts the agent (validated: exactly one).
  int cloud_of(int agent) const;
  /// c_ij [steps]: d of the shared cloud, or n of the link between their clouds.
  /// Only defined (validated) for agents that are neighbours.
  int controller_delay(int i, int j) const;
  /// Indices of agent i's neighbours, in the order of the file.
  std::vector<int> neighbor_indices(int i) const;
};

}  // namespace smcpc::config
