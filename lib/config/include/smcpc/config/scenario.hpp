#pragma once
// The scenario file as plain typed structs: one YAML file describes a whole run
// (timing, transport, cloud placement, controller tuning, agents). The schema is
// a public interface (README "Configuration reference"): keys may be added, never
// renamed. Everything here is validated by load_scenario() before it is returned.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

enum class Clock { lockstep, realtime };

struct Timing {
  double sample_time = 0.2;  ///< T [s], > 0
  double duration = 0.0;     ///< [s], > 0; the run has round(duration / T) steps
  Clock clock = Clock::lockstep;
  long steps() const;  ///< number of control steps in the run
};

/// QoS of one topic where it differs from transport.qos (unset: inherit).
struct TopicQosConfig {
  std::optional<int> depth;      ///< keep-last history depth [samples], 1..100000
  std::optional<bool> reliable;  ///< false: best effort
};

struct QosConfig {
  int depth = 16;           ///< keep-last history depth of every topic [samples], 1..100000
  double heartbeat = 0.05;  ///< Fast DDS reliable-writer heartbeat period [s], > 0
  /// Per-topic overrides by topic key: pose, prediction, command, actuation, truth, status.
  std::map<std::string, TopicQosConfig> topics;
};

struct Transport {
  std::string vendor = "inprocess";  ///< inprocess | fastdds | cyclonedds
  int domain_id = 0;                 ///< DDS domain, 0..232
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

struct ObserverConfig {
  ObserverKind kind = ObserverKind::kalman;
  /// Standard deviations of a force/torque disturbance entering through B
  /// [N, N, N m] (kalman).
  Vec3 process_noise{0.02, 0.02, 0.002};
  /// Standard deviations of the pose measurement [m, m, rad] (kalman).
  Vec3 measurement_noise{0.001, 0.001, 0.002};
  /// Poles of A - L C per axis (poles), each in (-1, 1).
  std::array<double, 2> poles{0.5, 0.5};
};

struct ControllerConfig {
  Vec3 q{0.02, 0.02, 0.3};       ///< reaching-law gain [1/s], > 0, 1 - qT > 0
  Vec3 c{0.15, 0.15, 0.2};       ///< sliding-surface slope [1/s], > 0
  Vec3 eps{0.005, 0.005, 0.01};  ///< switching gain [m/s^2, m/s^2, rad/s^2], > 0
  std::optional<Vec3> zeta;      ///< switching band; empty = auto: eps T / (1 - qT)
  int Nu = 2;                    ///< control horizon N_u, >= 0
  int Ny = 3;                    ///< output horizon N_y, >= 1
  Vec3 W_neighbor{30, 20, 0.2};  ///< diagonal of W_ij, >= 0
  Vec3 W_self{1, 1, 1};          ///< diagonal of W_i, > 0
  ObserverConfig observer;
  bool prediction = true;   ///< false: plain SMC on the stale measurement (baseline)
  bool cooperation = true;  ///< false: C-hat = 0
  bool saturation = false;  ///< clamp to the body-frame force box
  /// [steps] >= 1: a neighbour whose newest prediction is this many steps
  /// older than the one due drops out of the cooperative term (W_ij = 0)
  /// until it speaks again. Only realtime loses samples; lockstep never.
  int neighbor_timeout = 5;
};

struct Pose {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double phi = 0.0;  ///< [rad]
};

/// A UDP address.
struct UdpEndpoint {
  std::string host = "127.0.0.1";  ///< IPv4 dotted quad
  int port = 0;                    ///< 1..65535
};

/// The true body where it differs from the controller's model (plant.model:
/// table only); unset: the agent's mass / inertia.
struct BodyOverride {
  std::optional<double> mass;     ///< [kg], > 0
  std::optional<double> inertia;  ///< [kg m^2], > 0
};

struct Agent {
  std::string name;
  double mass = 0.0;     ///< [kg], > 0 (the controller's model, and the plant's unless overridden)
  double inertia = 0.0;  ///< [kg m^2], > 0
  BodyOverride plant;    ///< agents[*].plant: the true body on the table
  /// agents[*].board: this ABS's valve board when it is not the simulated
  /// table (devices.plant): a real USR-C322 has an address of its own.
  std::optional<UdpEndpoint> board;
  int sensor_delay = 0;    ///< s_i [steps]
  int actuator_delay = 0;  ///< a_i [steps]
  Pose initial;
  control::AgentReference reference;
  std::vector<std::string> neighbors;  ///< agents whose predictions this one uses
  ControllerConfig controller;         ///< defaults merged with agents[*].controller
  SourceMark mark;
};

/// One valve of an ABS (plant.thrusters replaces the paper's layout).
struct ThrusterConfig {
  std::array<double, 2> position{0.0, 0.0};  ///< body frame [m]
  /// Unit vector, body frame, force on the body: the file's may be off by
  /// 1e-6 in length and is stored normalised.
  std::array<double, 2> direction{1.0, 0.0};
  double force = 0.25;       ///< [N] when open, > 0
  double min_pulse = 0.005;  ///< [s], >= 0, shortest opening
  SourceMark mark;
};

/// Seeded disturbances of the table physics; all off by default.
struct DisturbanceConfig {
  std::array<double, 2> constant_force{0.0, 0.0};  ///< inertial [N] (table tilt)
  double constant_torque = 0.0;                    ///< [N m]
  double random_force = 0.0;  ///< std dev [N] of an inertial force held over each period (dust)
  double thrust_error = 0.0;  ///< std dev of each valve's relative thrust error, drawn once
  std::uint64_t seed = 1;     ///< any non-negative integer up to 2^64 - 1
};

/// The motion-capture model: what the relay sends to the sensor gateway.
struct ViconConfig {
  double rate = 100.0;        ///< capture rate [Hz], > 0
  Vec3 noise{0.0, 0.0, 0.0};  ///< std dev [m, m, rad], >= 0
  double dropout = 0.0;       ///< probability of an occluded frame, in [0, 1)
  std::uint64_t seed = 2;     ///< any non-negative integer up to 2^64 - 1
};

enum class PlantModel {
  discrete,  ///< the exact discrete model of section 3.3 (equivalence checks)
  table,     ///< rigid-body physics with valves as pulses (lib/devices)
};

struct PlantConfig {
  PlantModel model = PlantModel::discrete;
  int substeps = 10;  ///< RK4 sub-steps per period, >= 10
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
  UdpEndpoint plant{"127.0.0.1", 47100};           ///< the boards: valve frames go here
  UdpEndpoint sensor_gateway{"127.0.0.1", 47101};  ///< the relay sends pose frames here
  /// Steps without a fresh command after which a gateway closes every valve.
  int fail_safe_steps = 3;
  /// Lockstep only: resend an unacknowledged frame after this long [s].
  double resend_timeout = 0.02;
  /// Empty: one gateway per agent, named after it. Given: every agent on
  /// exactly one, names unique (validated).
  std::vector<ActuatorGatewayConfig> actuator_gateways;
};

/// How `smcpc launch` treats a process that exits or dies on its own.
enum class RestartPolicy {
  never,       ///< the run fails with it
  on_failure,  ///< restarted after a non-zero exit or a crash, up to `retries` times
};

struct RestartConfig {
  RestartPolicy policy = RestartPolicy::never;
  int retries = 3;       ///< restarts at most, >= 0 (on_failure)
  double backoff = 0.5;  ///< [s] > 0, before the first restart; doubled for each further one
};

/// The process kinds `smcpc launch` derives from a scenario.
inline constexpr std::string_view kProcessKinds[] = {"plant", "sensor-gateway", "actuator-gateway",
                                                     "cloud-node", "recorder"};

/// `hosts:` and `launch:`: where each process of the topology runs and how the
/// launcher supervises it. Process names: each cloud's name, each actuator
/// gateway's name (an agent's name when devices.actuator_gateways is empty),
/// "plant", "sensor-gateway" and "recorder".
struct LaunchConfig {
  std::map<std::string, std::string> hosts;      ///< process name -> host; unset: localhost
  std::map<std::string, std::string> vendors;    ///< process name -> fastdds | cyclonedds
  std::map<std::string, RestartConfig> restart;  ///< process kind -> policy; unset: never
  double grace_period = 5.0;                     ///< [s] > 0, from SIGTERM to SIGKILL when stopping
  double start_timeout = 60.0;  ///< [s] > 0, for every DDS endpoint to match before step 0
  double wait_report = 5.0;     ///< [s] > 0, a lockstep wait this long says what it waits for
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
