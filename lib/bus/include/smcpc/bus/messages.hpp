#pragma once
// The samples components exchange, as vendor-neutral domain types. Every
// sample names the agent it is about (its index in the scenario) and the step
// it belongs to. The DDS backends translate these to and from their generated
// wire types (idl/<Type>.idl, one file per type); nothing here knows about a
// vendor. Each type names its topic (kTopic); the one list of topics is in
// topics.hpp.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace smcpc::bus {

/// The topics, one per sample type. Their order is the order of `Samples`
/// in topics.hpp (checked there at compile time).
enum class Topic : std::uint8_t { pose, prediction, command, actuation, truth, status };

using AgentId = std::uint32_t;
using Step = std::int64_t;

/// Sensor -> controller: the pose measured at `step` (inertial frame).
struct PoseSample {
  static constexpr Topic kTopic = Topic::pose;
  static constexpr std::string_view kKey = "pose";  ///< in configuration and logs
  AgentId agent = 0;
  Step step = 0;
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double phi = 0.0;  ///< [rad]
};

/// Controller j -> controller i: j's predicted outputs, computed at step
/// `step` from data up to step - s_j; row r is for absolute step
/// first_step + r, three values (x [m], y [m], phi [rad]) per row.
struct PredictionSample {
  static constexpr Topic kTopic = Topic::prediction;
  static constexpr std::string_view kKey = "prediction";  ///< in configuration and logs
  AgentId agent = 0;
  Step step = 0;
  Step first_step = 0;
  std::vector<double> rows;
};

/// Controller -> actuator: the predicted input sequence U-hat, oldest first;
/// element e (f_x [N], f_y [N], f_T [N m], inertial frame) applies at step
/// `step` + e. `step` already includes the actuator delay a_i.
struct CommandSample {
  static constexpr Topic kTopic = Topic::command;
  static constexpr std::string_view kKey = "command";  ///< in configuration and logs
  AgentId agent = 0;
  Step step = 0;
  std::vector<double> inputs;
};

/// Actuator -> plant: the inertial-frame force and torque applied during
/// `step` (the in-process stand-in for the valve frames of the devices).
struct ActuationSample {
  static constexpr Topic kTopic = Topic::actuation;
  static constexpr std::string_view kKey = "actuation";  ///< in configuration and logs
  AgentId agent = 0;
  Step step = 0;
  double fx = 0.0;      ///< [N]
  double fy = 0.0;      ///< [N]
  double torque = 0.0;  ///< [N m]
};

/// Plant -> recorder: the true state at the start of `step` and the input
/// applied during it. For recording only; never read by a controller.
struct TruthSample {
  static constexpr Topic kTopic = Topic::truth;
  static constexpr std::string_view kKey = "truth";  ///< in configuration and logs
  AgentId agent = 0;
  Step step = 0;
  std::array<double, 6> state{};  ///< x [m], y [m], phi [rad], vx [m/s], vy [m/s], omega [rad/s]
  std::array<double, 3> input{};  ///< fx [N], fy [N], torque [N m]
};

/// What the plant hears from one process (StatusSample::clock_readings).
struct ClockReading {
  std::string process;     ///< e.g. "cloud-node/cloud-a"
  double one_way_s = 0.0;  ///< smallest recent (arrival at the plant - its sent_s) [s]
  bool operator==(const ClockReading&) const = default;
};

/// Every process -> launcher and monitors: health and progress, about once a
/// step and at least once a second. Keyed by process.
struct StatusSample {
  static constexpr Topic kTopic = Topic::status;
  static constexpr std::string_view kKey = "status";  ///< in configuration and logs
  enum class State : std::uint8_t { starting = 0, running = 1, stopping = 2, failed = 3 };
  std::string process;  ///< e.g. "cloud-node/cloud-a"
  Step step = 0;        ///< the last step the process completed
  State state = State::starting;
  std::uint64_t deadline_misses = 0;
  std::uint64_t late_samples = 0;
  std::uint64_t dropped_samples = 0;  ///< malformed input dropped at the boundary
  double latency_s = 0.0;             ///< newest measured link latency [s]
  /// Realtime: the run's step 0 [s since 1970], once agreed (the plant
  /// chooses it after the start barrier; see services/common/run_member.hpp);
  /// 0 until then and in lockstep.
  double epoch_s = 0.0;
  /// The run the process belongs to (transport.run_id, at most 64
  /// characters): what `smcpc launch` names when it finds another run.
  std::string run;
  /// The sender's wall clock when it wrote this sample [s since 1970].
  double sent_s = 0.0;
  /// Only in the plant's status: for each process it hears, the smallest
  /// recent one-way reading (its delay from that process minus that
  /// process's clock offset). Half of what a process needs to estimate its
  /// offset to the plant's clock (runtime/clock_offset.hpp). At most
  /// kMaxClockReadings.
  std::vector<ClockReading> clock_readings{};
  /// The sender's clock minus the plant's [s], estimated; 0 until known.
  double clock_offset_s = 0.0;
  /// The estimate's error bound [s] (half the round trip); negative until known.
  double clock_offset_error_s = -1.0;
  static constexpr std::size_t kMaxClockReadings = 256;
};

}  // namespace smcpc::bus
