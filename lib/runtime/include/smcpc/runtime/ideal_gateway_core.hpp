#pragma once
// The actuator gateway of plant.model: discrete, without sockets: from the
// controllers' command sequences to one wrench frame per agent per step,
// the inertial force and torque the exact discrete model (section 3.3)
// applies during that step. The ideal actuator realises any wrench exactly,
// so there are no valves, no allocation and no attitude here: the frame
// carries exactly what ActuatorComponent publishes in process as the
// ActuationSample of that step (both follow command_hold.hpp: the delay
// already in the command's step, element k - step of the newest command
// released, its last element beyond its end, zero before any command).
//
// Per step k: on_command() for every command that arrived, then step(k).
// A frame's header is {agent, sequence, k}; the sequence counts the frames
// of that agent, 0, 1, 2, ... (a link that renumbers may overwrite it).
//
// The frame is produced whatever the wrench; one that devices::check()
// refuses (non-finite, or a component beyond devices::kMaxWrench) is counted
// as unsendable, since a receiver would drop it and the plant would apply
// zero instead.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "smcpc/devices/frames.hpp"
#include "smcpc/runtime/command_hold.hpp"
#include "smcpc/runtime/contract.hpp"

namespace smcpc::runtime {

struct IdealGatewayCounters {
  std::uint64_t queued = 0;             ///< commands for a new step
  std::uint64_t duplicates = 0;         ///< commands for a step held or waiting: replaced it
  std::uint64_t stale = 0;              ///< commands older than the one held: ignored
  std::uint64_t frames = 0;             ///< wrench frames produced
  std::uint64_t waiting_steps = 0;      ///< steps before any command: zero wrench
  std::uint64_t unsendable_frames = 0;  ///< frames devices::check() refuses
};

class IdealActuatorGatewayCore {
 public:
  /// `agents` are the scenario indices driven, in the order step() returns
  /// their frames. Throws std::invalid_argument naming the value: no
  /// agents, an agent twice or >= 65536. `logger_name` is looked up with
  /// spdlog::get() when a line is due (stale commands, 1st, 2nd, 4th, ...).
  explicit IdealActuatorGatewayCore(const std::vector<AgentId>& agents,
                                    std::string logger_name = "gateway.actuator.ideal");
  IdealActuatorGatewayCore(const IdealActuatorGatewayCore&) = delete;
  IdealActuatorGatewayCore& operator=(const IdealActuatorGatewayCore&) = delete;

  bool serves(AgentId agent) const noexcept;

  /// A command from the bus. std::nullopt (not counted) for an agent not
  /// driven here. Allocates (the command is kept); never throws otherwise.
  std::optional<CommandArrival> on_command(const CommandSample& command,
                                           std::optional<Step> release = std::nullopt);

  /// The wrench frame of every agent for step k; steps increase. Valid until
  /// the next call, one per agent in construction order.
  std::span<const devices::WrenchFrame> step(Step k);

  /// Throws std::out_of_range for an agent not driven here.
  const IdealGatewayCounters& counters(AgentId agent) const;

 private:
  struct Board {
    AgentId agent = 0;
    CommandHold hold;
    std::uint32_t sequence = 0;  // of the next frame
    IdealGatewayCounters counters;
  };
  Board* board(AgentId agent) noexcept;

  std::string logger_;
  std::vector<Board> boards_;
  std::vector<devices::WrenchFrame> frames_;
};

}  // namespace smcpc::runtime
