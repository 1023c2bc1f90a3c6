#include "smcpc/runtime/sensor_gateway_core.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "device_log.hpp"

namespace smcpc::runtime {
namespace {

constexpr const char* kLogger = "gateway.sensor";

// Beyond this |capture_time / T| a step index would not fit an int64 exactly.
constexpr double kLargestStep = 9.0e15;

}  // namespace

std::string_view pose_frame_fate_name(PoseFrameFate f) noexcept {
  switch (f) {
    case PoseFrameFate::candidate:
      return "candidate";
    case PoseFrameFate::not_nearest:
      return "not_nearest";
    case PoseFrameFate::between_steps:
      return "between_steps";
    case PoseFrameFate::occluded:
      return "occluded";
    case PoseFrameFate::late:
      return "late";
    case PoseFrameFate::too_early:
      return "too_early";
    case PoseFrameFate::unknown_agent:
      return "unknown_agent";
  }
  return "unknown";
}

SensorGatewayCore::SensorGatewayCore(std::vector<SensorAgent> agents, SensorGatewayOptions options,
                                     Bus& bus)
    : options_(options), bus_(bus), last_published_(options.start_step - 1) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("sensor gateway: " + what);
  };
  if (agents.empty()) bad("no agents to serve");
  if (!std::isfinite(options_.period) || options_.period <= 0.0) {
    bad("period " + std::to_string(options_.period) + " [s] must be finite and > 0");
  }
  if (!std::isfinite(options_.capture_rate) || options_.capture_rate <= 0.0) {
    bad("capture_rate " + std::to_string(options_.capture_rate) + " [Hz] must be finite and > 0");
  }
  if (options_.window_steps < 1) bad("window_steps must be >= 1");
  // The relative margin keeps a frame exactly half a period away (up to
  // rounding) a candidate.
  half_capture_period_ = 0.5 / options_.capture_rate * (1.0 + 1e-9);
  for (auto& a : agents) {
    if (track(a.agent)) {
      bad("agent '" + a.name + "' (index " + std::to_string(a.agent) + ") is given twice");
    }
    Track t;
    t.spec = std::move(a);
    t.ring.resize(options_.window_steps + 1);
    for (auto& s : t.ring) s.step = last_published_;  // nothing held
    tracks_.push_back(std::move(t));
  }
}

SensorGatewayCore::Track* SensorGatewayCore::track(AgentId agent) noexcept {
  for (auto& t : tracks_) {
    if (t.spec.agent == agent) return &t;
  }
  return nullptr;
}

const SensorCounters& SensorGatewayCore::counters(AgentId agent) const {
  for (const auto& t : tracks_) {
    if (t.spec.agent == agent) return t.counters;
  }
  throw std::out_of_range("sensor gateway: agent index " + std::to_string(agent) +
                          " is not served by this gateway");
}

SensorGatewayCore::Slot& SensorGatewayCore::slot(Track& t, Step k) noexcept {
  const auto n = static_cast<Step>(t.ring.size());
  return t.ring[static_cast<std::size_t>(((k % n) + n) % n)];
}

PoseFrameFate SensorGatewayCore::count(Track* t, PoseFrameFate fate) noexcept {
  if (t) ++t->counters.frames[static_cast<std::size_t>(fate)];
  return fate;
}

PoseFrameFate SensorGatewayCore::on_frame(const devices::PoseFrame& f) noexcept {
  Track* t = track(f.header.agent);
  if (!t) return PoseFrameFate::unknown_agent;
  const double q = f.capture_time / options_.period;
  if (!(std::abs(q) < kLargestStep)) return count(t, PoseFrameFate::too_early);
  const Step k = std::llround(q);
  const double distance = std::abs(f.capture_time - static_cast<double>(k) * options_.period);
  if (distance > half_capture_period_) return count(t, PoseFrameFate::between_steps);
  if (k <= last_published_) return count(t, PoseFrameFate::late);
  if (k > last_published_ + static_cast<Step>(options_.window_steps)) {
    return count(t, PoseFrameFate::too_early);
  }
  if (f.occluded) return count(t, PoseFrameFate::occluded);
  Slot& s = slot(*t, k);
  if (s.step != k) {
    s.step = k;  // an older step's slot, already published: reuse it
    s.has = false;
  }
  if (s.has && !(distance < s.distance)) return count(t, PoseFrameFate::not_nearest);
  s.has = true;
  s.distance = distance;
  s.pose = PoseSample{t->spec.agent, k, f.x, f.y, f.phi};
  return count(t, PoseFrameFate::candidate);
}

std::size_t SensorGatewayCore::publish(Step k) {
  std::size_t n = 0;
  for (auto& t : tracks_) {
    Slot& s = slot(t, k);
    if (s.step == k && s.has) {
      bus_.publish(s.pose);
      ++t.counters.published;
      ++n;
    } else {
      ++t.counters.missing;
      device_logger(kLogger)->debug("agent='{}' step={} no pose sample (occluded or missing frame)",
                                    t.spec.name, k);
    }
    s.has = false;
  }
  last_published_ = k;
  return n;
}

}  // namespace smcpc::runtime
