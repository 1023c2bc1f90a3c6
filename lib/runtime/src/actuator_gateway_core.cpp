#include "smcpc/runtime/actuator_gateway_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "device_log.hpp"

namespace smcpc::runtime {
namespace {

bool power_of_two(std::uint64_t n) {
  return n != 0 && (n & (n - 1)) == 0;
}

void close_valves(ValveOutput& out) {
  out.element = -1;
  out.requested.setZero();
  auto& a = out.allocation;
  std::fill(a.valve_force.begin(), a.valve_force.end(), 0.0);
  a.requested_body.setZero();
  a.achieved_body.setZero();
  a.achieved_inertial.setZero();
  a.torque_fraction = 1.0;
  a.force_fraction = 1.0;
  a.valve_time = 0.0;
  a.saturated = false;
  a.status = devices::AllocationStatus::exact;
  std::fill(out.pulses.on_time.begin(), out.pulses.on_time.end(), 0.0);
}

}  // namespace

std::string_view gateway_state_name(GatewayState s) noexcept {
  switch (s) {
    case GatewayState::waiting:
      return "waiting";
    case GatewayState::fresh:
      return "fresh";
    case GatewayState::holding:
      return "holding";
    case GatewayState::fail_safe:
      return "fail_safe";
  }
  return "unknown";
}

std::string_view command_reject_name(CommandReject r) noexcept {
  switch (r) {
    case CommandReject::wrong_length:
      return "wrong_length";
    case CommandReject::non_finite:
      return "non_finite";
    case CommandReject::force_out_of_range:
      return "force_out_of_range";
    case CommandReject::step_out_of_range:
      return "step_out_of_range";
    case CommandReject::queue_full:
      return "queue_full";
  }
  return "unknown";
}

std::uint64_t GatewayCounters::rejected_total() const noexcept {
  return std::accumulate(rejected.begin(), rejected.end(), std::uint64_t{0});
}

struct ActuatorGatewayCore::Board {
  struct Slot {
    bool used = false;
    Step step = 0;
    Step release = 0;            // >= step: network.impairments' extra delay
    std::vector<double> inputs;  // grows to the longest sequence seen, then reused
  };

  Board(GatewayAgent a, std::size_t slots_count)
      : spec(std::move(a)),
        logger("gateway.actuator." + spec.name),
        allocator(spec.layout),
        slots(slots_count),
        phi(spec.initial_phi) {
    for (const auto& t : spec.layout.thrusters) {
      force_reach += t.force;
      torque_reach += t.force * std::abs(devices::lever_arm(t));
    }
  }

  GatewayAgent spec;
  std::string logger;
  devices::Allocator allocator;
  double force_reach = 0.0;   // [N] every valve open at once: no wrench is larger
  double torque_reach = 0.0;  // [N m]
  std::vector<Slot> slots;    // max_pending + 1: the pending ones and the held one
  int held = -1;
  double phi;
  Step pose_step = 0;
  bool have_pose = false;
  GatewayState state = GatewayState::waiting;
  GatewayCounters counters;
};

ActuatorGatewayCore::ActuatorGatewayCore(std::vector<GatewayAgent> agents,
                                         ActuatorGatewayOptions options)
    : options_(options), current_(options.start_step - 1) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("actuator gateway: " + what);
  };
  if (agents.empty()) bad("no agents to drive");
  if (!std::isfinite(options_.period) || options_.period <= 0.0 ||
      options_.period > devices::kMaxPeriod) {
    bad("period " + std::to_string(options_.period) + " [s] must be in (0, " +
        std::to_string(devices::kMaxPeriod) + "]");
  }
  if (options_.fail_safe_steps < 0) {
    bad("fail_safe_steps " + std::to_string(options_.fail_safe_steps) + " must be >= 0");
  }
  if (options_.max_elements < 1) bad("max_elements must be >= 1");
  if (!std::isfinite(options_.force_limit_factor) || options_.force_limit_factor <= 0.0) {
    bad("force_limit_factor " + std::to_string(options_.force_limit_factor) + " must be > 0");
  }
  if (options_.max_step_distance <= 0) {
    bad("max_step_distance " + std::to_string(options_.max_step_distance) + " must be > 0");
  }
  if (options_.max_pending < 1) bad("max_pending must be >= 1");
  for (auto& a : agents) {
    if (a.agent > 0xFFFFu) {
      bad("agent '" + a.name + "' has index " + std::to_string(a.agent) +
          "; valve frames carry indices below 65536");
    }
    if (serves(a.agent)) {
      bad("agent '" + a.name + "' (index " + std::to_string(a.agent) + ") is given twice");
    }
    if (a.layout.thrusters.size() > devices::kMaxValves) {
      bad("agent '" + a.name + "': " + std::to_string(a.layout.thrusters.size()) +
          " thrusters, but a valve frame carries at most " + std::to_string(devices::kMaxValves));
    }
    if (!std::isfinite(a.initial_phi)) bad("agent '" + a.name + "': initial_phi is not finite");
    const std::string name = a.name;
    try {
      boards_.push_back(std::make_unique<Board>(std::move(a), options_.max_pending + 1));
    } catch (const std::invalid_argument& e) {
      bad("agent '" + name + "': " + e.what());
    }
    const Board& b = *boards_.back();
    ValveOutput out;
    out.agent = b.spec.agent;
    const std::size_t n = b.spec.layout.thrusters.size();
    out.allocation.valve_force.assign(n, 0.0);
    out.pulses.on_time.assign(n, 0.0);
    out.pulses.period = options_.period;
    out.phi = b.phi;
    outputs_.push_back(std::move(out));
  }
}

ActuatorGatewayCore::~ActuatorGatewayCore() = default;

bool ActuatorGatewayCore::serves(AgentId agent) const noexcept {
  return std::any_of(boards_.begin(), boards_.end(),
                     [agent](const auto& b) { return b->spec.agent == agent; });
}

ActuatorGatewayCore::Board& ActuatorGatewayCore::board(AgentId agent) {
  for (auto& b : boards_) {
    if (b->spec.agent == agent) return *b;
  }
  throw std::out_of_range("actuator gateway: agent index " + std::to_string(agent) +
                          " is not driven by this gateway");
}

const ActuatorGatewayCore::Board& ActuatorGatewayCore::board(AgentId agent) const {
  for (const auto& b : boards_) {
    if (b->spec.agent == agent) return *b;
  }
  throw std::out_of_range("actuator gateway: agent index " + std::to_string(agent) +
                          " is not driven by this gateway");
}

const GatewayCounters& ActuatorGatewayCore::counters(AgentId agent) const {
  return board(agent).counters;
}

GatewayState ActuatorGatewayCore::state(AgentId agent) const {
  return board(agent).state;
}

std::optional<CommandReject> ActuatorGatewayCore::check(const Board& b,
                                                        const CommandSample& c) const {
  const std::size_t n = c.inputs.size();
  if (n == 0 || n % 3 != 0 || n / 3 > options_.max_elements) return CommandReject::wrong_length;
  for (double v : c.inputs) {
    if (!std::isfinite(v)) return CommandReject::non_finite;
  }
  const double f_max = options_.force_limit_factor * b.force_reach;
  const double t_max = options_.force_limit_factor * b.torque_reach;
  for (std::size_t e = 0; e < n; e += 3) {
    if (std::hypot(c.inputs[e], c.inputs[e + 1]) > f_max || std::abs(c.inputs[e + 2]) > t_max) {
      return CommandReject::force_out_of_range;
    }
  }
  // Bounds from the current step, so the command's arbitrary step is only
  // compared, never subtracted (no overflow).
  const Step lo = current_ - options_.max_step_distance;
  const Step hi = current_ + options_.max_step_distance;
  if (c.step < lo || c.step > hi) return CommandReject::step_out_of_range;
  return std::nullopt;
}

void ActuatorGatewayCore::reject(Board& b, const CommandSample& c, CommandReject reason) {
  const std::uint64_t n = ++b.counters.rejected[static_cast<std::size_t>(reason)];
  if (power_of_two(n)) {
    device_logger(b.logger)->warn(
        "agent='{}' step={} rejected command for step={} ({} values): reason='{}' ({} so "
        "far)",
        b.spec.name, current_ + 1, c.step, c.inputs.size(), command_reject_name(reason), n);
  }
}

std::optional<CommandReject> ActuatorGatewayCore::on_command(const CommandSample& c,
                                                             std::optional<Step> release) {
  Board* bp = nullptr;
  for (auto& b : boards_) {
    if (b->spec.agent == c.agent) bp = b.get();
  }
  if (!bp) return std::nullopt;
  Board& b = *bp;
  if (auto reason = check(b, c)) {
    reject(b, c, *reason);
    return reason;
  }
  if (b.held >= 0 && c.step < b.slots[static_cast<std::size_t>(b.held)].step) {
    ++b.counters.outdated;  // rule 2: never go back to an older sequence
    return std::nullopt;
  }
  // A command for a step already held or waiting replaces it (the later
  // arrival wins, as in ActuatorComponent's delay line).
  Board::Slot* slot = nullptr;
  std::size_t pending = 0;
  for (std::size_t i = 0; i < b.slots.size(); ++i) {
    auto& s = b.slots[i];
    if (!s.used) continue;
    if (s.step == c.step) slot = &s;
    if (static_cast<int>(i) != b.held) ++pending;
  }
  if (!slot) {
    if (pending >= options_.max_pending) {
      reject(b, c, CommandReject::queue_full);
      return CommandReject::queue_full;
    }
    for (auto& s : b.slots) {
      if (!s.used) {
        slot = &s;
        break;
      }
    }
  }
  slot->used = true;
  slot->step = c.step;
  slot->release = std::max(c.step, release.value_or(c.step));
  slot->inputs.assign(c.inputs.begin(), c.inputs.end());
  ++b.counters.accepted;
  return std::nullopt;
}

void ActuatorGatewayCore::on_pose(const PoseSample& p) noexcept {
  for (auto& b : boards_) {
    if (b->spec.agent != p.agent) continue;
    if (!std::isfinite(p.phi) || (b->have_pose && p.step < b->pose_step)) return;
    // As for commands (rule 6): a pose far from the current step would
    // otherwise win over every real one after it and freeze the attitude.
    if (p.step > current_ + options_.max_step_distance ||
        p.step < current_ - options_.max_step_distance)
      return;
    b->phi = p.phi;
    b->pose_step = p.step;
    b->have_pose = true;
    return;
  }
}

std::span<const ValveOutput> ActuatorGatewayCore::step(Step k) {
  current_ = k;
  for (std::size_t i = 0; i < boards_.size(); ++i) run(*boards_[i], k, outputs_[i]);
  return outputs_;
}

void ActuatorGatewayCore::run(Board& b, Step k, ValveOutput& out) {
  // Rules 1-2: the freshest command whose first step has come.
  int best = b.held;
  for (std::size_t i = 0; i < b.slots.size(); ++i) {
    const auto& s = b.slots[i];
    if (!s.used || s.release > k) continue;
    if (best < 0 || s.step >= b.slots[static_cast<std::size_t>(best)].step) {
      best = static_cast<int>(i);
    }
  }
  for (std::size_t i = 0; i < b.slots.size(); ++i) {
    auto& s = b.slots[i];
    if (s.used && s.release <= k && static_cast<int>(i) != best) s.used = false;
  }
  b.held = best;

  // Rules 3-5.
  const Board::Slot* held = best >= 0 ? &b.slots[static_cast<std::size_t>(best)] : nullptr;
  // Never negative, even if a caller repeats or rewinds a step (the held
  // command may then start after k): that is run as its first element.
  const Step age = held ? std::max<Step>(0, k - held->step) : 0;
  GatewayState next = GatewayState::waiting;
  if (held) {
    next = age == 0                          ? GatewayState::fresh
           : age <= options_.fail_safe_steps ? GatewayState::holding
                                             : GatewayState::fail_safe;
  }
  if (next == GatewayState::fail_safe && b.state != GatewayState::fail_safe) {
    ++b.counters.fail_safe_entries;
    device_logger(b.logger)->warn(
        "agent='{}' step={} fail-safe: every valve closed; the newest command (step={}) "
        "is {} steps old, more than fail_safe_steps={}",
        b.spec.name, k, held->step, age, options_.fail_safe_steps);
  } else if (b.state == GatewayState::fail_safe && next != GatewayState::fail_safe) {
    device_logger(b.logger)->info(
        "agent='{}' step={} fail-safe cleared: command step={} ({} steps old), state='{}'",
        b.spec.name, k, held->step, age, gateway_state_name(next));
  } else if (b.state == GatewayState::waiting && next != GatewayState::waiting) {
    device_logger(b.logger)->info("agent='{}' step={} first command (step={}), state='{}'",
                                  b.spec.name, k, held->step, gateway_state_name(next));
  }
  b.state = next;

  out.step = k;
  out.state = next;
  out.command_step = held ? held->step : -1;
  out.phi = b.phi;
  switch (next) {
    case GatewayState::waiting:
      ++b.counters.waiting_steps;
      break;
    case GatewayState::fresh:
      ++b.counters.fresh_steps;
      break;
    case GatewayState::holding:
      ++b.counters.holding_steps;
      break;
    case GatewayState::fail_safe:
      ++b.counters.fail_safe_steps;
      break;
  }
  if (next == GatewayState::fresh || next == GatewayState::holding) {
    // Eq. 26: element `age`, the last one beyond the end of the sequence.
    const auto elements = static_cast<Step>(held->inputs.size() / 3);
    const auto e = static_cast<std::size_t>(std::min(age, elements - 1));
    out.element = static_cast<int>(e);
    out.requested = {held->inputs[3 * e], held->inputs[3 * e + 1], held->inputs[3 * e + 2]};
    b.allocator.allocate(out.requested, b.phi, out.allocation);
    devices::modulate_pulses(std::span<const double>(out.allocation.valve_force), b.spec.layout,
                             options_.period, out.pulses);
    if (out.allocation.saturated) ++b.counters.saturated_steps;
  } else {
    close_valves(out);
  }

  auto& f = out.frame;
  f.header.agent = static_cast<std::uint16_t>(b.spec.agent);
  f.header.sequence = 0;
  f.header.step = k;
  f.period = options_.period;
  f.fail_safe = next == GatewayState::fail_safe;
  f.valve_count = static_cast<std::uint8_t>(out.pulses.on_time.size());
  f.on_time.fill(0.0);
  std::copy(out.pulses.on_time.begin(), out.pulses.on_time.end(), f.on_time.begin());
}

}  // namespace smcpc::runtime
