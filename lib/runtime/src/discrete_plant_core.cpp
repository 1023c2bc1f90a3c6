#include "smcpc/runtime/discrete_plant_core.hpp"

#include <stdexcept>
#include <string>

#include "device_log.hpp"
#include "smcpc/runtime/agent_plan.hpp"

namespace smcpc::runtime {
namespace {

constexpr const char* kLogger = "plant.discrete";

std::string where(const config::Scenario& sc) {
  return "discrete plant: scenario '" + (sc.source.empty() ? sc.name : sc.source) + "': ";
}

}  // namespace

DiscretePlantCore::DiscretePlantCore(const config::Scenario& sc, Bus& bus,
                                     DiscretePlantOptions options)
    : period_(sc.timing.sample_time), options_(options), bus_(bus) {
  if (sc.agents.size() > 0x10000u) {
    throw std::invalid_argument(where(sc) + std::to_string(sc.agents.size()) +
                                " agents; frames carry indices below 65536");
  }
  if (options_.max_steps_ahead < 1) {
    throw std::invalid_argument(where(sc) + "max_steps_ahead " +
                                std::to_string(options_.max_steps_ahead) + " must be >= 1");
  }
  const std::vector<AgentPlan> plans = plan_agents(sc);
  bodies_.reserve(plans.size());
  const auto slots = static_cast<std::size_t>(options_.max_steps_ahead);
  for (const auto& p : plans) {
    bodies_.push_back(Body{p.name,
                           DiscreteBody(p),
                           std::vector<devices::WrenchFrame>(slots),
                           std::vector<bool>(slots, false),
                           {}});
  }
  frames_.resize(bodies_.size());
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    frames_[i].header.agent = static_cast<std::uint16_t>(i);
  }
}

std::span<const devices::PoseFrame> DiscretePlantCore::capture(Step k) {
  const double t = static_cast<double>(k) * period_;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const PoseSample y = bodies_[i].body.measurement(static_cast<AgentId>(i), k);
    devices::PoseFrame& f = frames_[i];
    f.header.step = k;
    f.capture_time = t;
    f.x = y.x;
    f.y = y.y;
    f.phi = y.phi;
    f.occluded = false;
  }
  return frames_;
}

WrenchVerdict DiscretePlantCore::apply(const devices::WrenchFrame& f) noexcept {
  if (f.header.agent >= bodies_.size()) {
    ++unknown_agent_frames_;
    return WrenchVerdict::unknown_agent;
  }
  Body& b = bodies_[f.header.agent];
  const auto verdict = [&b](WrenchVerdict v) {
    ++b.counters.frames[static_cast<std::size_t>(v)];
    return v;
  };
  if (f.header.step <= last_advanced_) return verdict(WrenchVerdict::late);
  if (f.header.step > last_advanced_ + options_.max_steps_ahead) {
    return verdict(WrenchVerdict::too_early);
  }
  // Steps last+1 .. last+max_steps_ahead map to distinct slots.
  const auto slot = static_cast<std::size_t>(f.header.step % options_.max_steps_ahead);
  b.slots[slot] = f;
  b.filled[slot] = true;
  return verdict(WrenchVerdict::applied);
}

void DiscretePlantCore::advance(Step k) {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    const auto slot = static_cast<std::size_t>(
        ((k % options_.max_steps_ahead) + options_.max_steps_ahead) % options_.max_steps_ahead);
    const bool input = b.filled[slot] && b.slots[slot].header.step == k;
    const devices::WrenchFrame& f = b.slots[slot];
    const control::Vector3 u =
        input ? control::Vector3(f.fx, f.fy, f.torque) : control::Vector3::Zero();
    if (b.filled[slot] && f.header.step <= k) b.filled[slot] = false;
    if (!input) {
      ++b.counters.missing_steps;
      device_logger(kLogger)->debug("agent='{}' step={} no wrench frame: zero input", b.name, k);
    }
    bus_.publish(b.body.truth(static_cast<AgentId>(i), k, u));
    b.body.step(u);
  }
  last_advanced_ = k;
}

}  // namespace smcpc::runtime
