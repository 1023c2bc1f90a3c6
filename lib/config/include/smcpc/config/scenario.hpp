#pragma once
// The scenario file as plain typed structs: one YAML file describes a whole run
// (timing, transport, cloud placement, controller tuning, agents). The schema is
// a public interface (README "Configuration reference"): keys may be added, never
// renamed. Everything here is validated by load_scenario() before it is returned.

#include <array>
#include <map>
#include <optional>
#include <string>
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
};

struct Pose {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double phi = 0.0;  ///< [rad]
};

struct Agent {
  std::string name;
  double mass = 0.0;       ///< [kg], > 0
  double inertia = 0.0;    ///< [kg m^2], > 0
  int sensor_delay = 0;    ///< s_i [steps]
  int actuator_delay = 0;  ///< a_i [steps]
  Pose initial;
  control::AgentReference reference;
  std::vector<std::string> neighbors;  ///< agents whose predictions this one uses
  ControllerConfig controller;         ///< defaults merged with agents[*].controller
  SourceMark mark;
};

struct Scenario {
  std::string name;
  std::string source;  ///< the file it was loaded from
  Timing timing;
  Transport transport;
  std::vector<Cloud> clouds;
  std::vector<Link> links;
  std::vector<Agent> agents;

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
