#include "smcpc/runtime/ideal_gateway_core.hpp"

#include <stdexcept>
#include <utility>

#include "device_log.hpp"

namespace smcpc::runtime {
namespace {

bool power_of_two(std::uint64_t n) {
  return n != 0 && (n & (n - 1)) == 0;
}

}  // namespace

IdealActuatorGatewayCore::IdealActuatorGatewayCore(const std::vector<AgentId>& agents,
                                                   std::string logger_name)
    : logger_(std::move(logger_name)) {
  const auto bad = [this](const std::string& what) {
    throw std::invalid_argument("ideal actuator gateway '" + logger_ + "': " + what);
  };
  if (agents.empty()) bad("no agents to drive");
  for (AgentId a : agents) {
    if (a > 0xFFFFu) {
      bad("agent index " + std::to_string(a) + "; wrench frames carry indices below 65536");
    }
    if (serves(a)) bad("agent index " + std::to_string(a) + " is given twice");
    Board b;
    b.agent = a;
    boards_.push_back(std::move(b));
    devices::WrenchFrame f;
    f.header.agent = static_cast<std::uint16_t>(a);
    frames_.push_back(f);
  }
}

bool IdealActuatorGatewayCore::serves(AgentId agent) const noexcept {
  for (const auto& b : boards_) {
    if (b.agent == agent) return true;
  }
  return false;
}

IdealActuatorGatewayCore::Board* IdealActuatorGatewayCore::board(AgentId agent) noexcept {
  for (auto& b : boards_) {
    if (b.agent == agent) return &b;
  }
  return nullptr;
}

const IdealGatewayCounters& IdealActuatorGatewayCore::counters(AgentId agent) const {
  for (const auto& b : boards_) {
    if (b.agent == agent) return b.counters;
  }
  throw std::out_of_range("ideal actuator gateway '" + logger_ + "': agent index " +
                          std::to_string(agent) + " is not driven by this gateway");
}

std::optional<CommandArrival> IdealActuatorGatewayCore::on_command(const CommandSample& c,
                                                                   std::optional<Step> release) {
  Board* b = board(c.agent);
  if (!b) return std::nullopt;
  const CommandArrival arrival = b->hold.push(c, release.value_or(c.step));
  switch (arrival) {
    case CommandArrival::queued:
      ++b->counters.queued;
      break;
    case CommandArrival::duplicate:
      ++b->counters.duplicates;
      break;
    case CommandArrival::stale: {
      const std::uint64_t n = ++b->counters.stale;
      if (power_of_two(n)) {
        device_logger(logger_)->warn(
            "agent={} ignored stale command for step={}: older than the one held (step={}) ({} "
            "so far)",
            b->agent, c.step, b->hold.held_step(), n);
      }
      break;
    }
  }
  return arrival;
}

std::span<const devices::WrenchFrame> IdealActuatorGatewayCore::step(Step k) {
  for (std::size_t i = 0; i < boards_.size(); ++i) {
    Board& b = boards_[i];
    const auto u = b.hold.input(k);
    devices::WrenchFrame& f = frames_[i];
    f.header.sequence = b.sequence++;
    f.header.step = k;
    f.fx = u[0];
    f.fy = u[1];
    f.torque = u[2];
    ++b.counters.frames;
    if (!b.hold.holding()) ++b.counters.waiting_steps;
    if (devices::check(f)) {
      const std::uint64_t n = ++b.counters.unsendable_frames;
      if (power_of_two(n)) {
        device_logger(logger_)->warn(
            "agent={} step={} wrench ({}, {}, {}) is not sendable (non-finite or beyond {}) ({} "
            "so far)",
            b.agent, k, f.fx, f.fy, f.torque, devices::kMaxWrench, n);
      }
    }
  }
  return frames_;
}

}  // namespace smcpc::runtime
