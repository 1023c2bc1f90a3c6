#include "smcpc/runtime/table_plant_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "device_log.hpp"
#include "smcpc/runtime/device_config.hpp"

namespace smcpc::runtime {
namespace {

constexpr const char* kLogger = "plant.table";

std::string where(const config::Scenario& sc, const config::Agent& ag) {
  return "scenario '" + (sc.source.empty() ? sc.name : sc.source) + "': agent '" + ag.name + "': ";
}

devices::TablePlant make_plant(const config::Scenario& sc, const config::Agent& ag,
                               const devices::TableParameters& params,
                               const devices::TableDisturbance& d) {
  try {
    return devices::TablePlant(params, d);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where(sc, ag) + "plant.disturbance: " + e.what());
  }
}

devices::ViconModel make_vicon(const config::Scenario& sc, const config::Agent& ag,
                               const devices::MeasurementNoise& n) {
  try {
    return devices::ViconModel(n);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where(sc, ag) + "plant.vicon: " + e.what());
  }
}

}  // namespace

TablePlantCore::TablePlantCore(const config::Scenario& sc, Bus& bus, TablePlantOptions options)
    : period_(sc.timing.sample_time), options_(options), bus_(bus), last_advanced_(-1) {
  if (!std::isfinite(period_) || period_ <= 0.0 || period_ > devices::kMaxPeriod) {
    throw std::invalid_argument("table plant: sample_time " + std::to_string(period_) +
                                " [s] must be in (0, " + std::to_string(devices::kMaxPeriod) + "]");
  }
  if (sc.agents.size() > 0x10000u) {
    throw std::invalid_argument("table plant: " + std::to_string(sc.agents.size()) +
                                " agents; frames carry indices below 65536");
  }
  const devices::ThrusterLayout layout = thruster_layout(sc);
  frames_per_step_ = runtime::frames_per_step(sc);
  for (int i = 0; i < static_cast<int>(sc.agents.size()); ++i) {
    const auto& ag = sc.agents[static_cast<std::size_t>(i)];
    devices::TableParameters params = table_parameters(sc, i, layout);
    devices::TableParameters sub = params;
    // A sub-interval is T / n long: as many RK4 steps per second as a period.
    sub.min_substeps = std::max(1, (params.min_substeps + frames_per_step_ - 1) / frames_per_step_);
    Body b{ag.name,
           make_plant(sc, ag, params, table_disturbance(sc, i)),
           make_vicon(sc, ag, vicon_noise(sc, i)),
           {},
           false,
           {},
           {},
           sub,
           {},
           {}};
    b.state.x = ag.initial.x;  // at rest (start-up convention, as DiscretePlant)
    b.state.y = ag.initial.y;
    b.state.phi = ag.initial.phi;
    const std::size_t n = layout.thrusters.size();
    b.pulses.on_time.assign(n, 0.0);
    b.pulses.period = period_;
    b.sub.on_time.assign(n, 0.0);
    b.sub.period = period_ / frames_per_step_;
    bodies_.push_back(std::move(b));
  }
  frames_.reserve(bodies_.size() * static_cast<std::size_t>(frames_per_step_));
}

devices::PoseFrame TablePlantCore::measure(Body& b, std::size_t agent, Step k, double t,
                                           const devices::BodyState& s) {
  devices::PoseFrame f;
  f.header.agent = static_cast<std::uint16_t>(agent);
  f.header.step = k;
  f.capture_time = t;
  if (const auto pose = b.vicon.measure(s)) {
    f.x = pose->x;
    f.y = pose->y;
    f.phi = pose->phi;
  } else {
    f.occluded = true;  // x, y, phi stay +0.0 (docs/protocol.md)
    ++b.counters.occluded_frames;
  }
  return f;
}

std::span<const devices::PoseFrame> TablePlantCore::capture(Step k) {
  frames_.clear();
  const double t = static_cast<double>(k) * period_;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    frames_.push_back(measure(bodies_[i], i, k, t, bodies_[i].state));
  }
  return frames_;
}

ValveFrameVerdict TablePlantCore::apply(const devices::ValveFrame& f) noexcept {
  if (f.header.agent >= bodies_.size()) return ValveFrameVerdict::unknown_agent;
  Body& b = bodies_[f.header.agent];
  const auto verdict = [&b](ValveFrameVerdict v) {
    ++b.counters.frames[static_cast<std::size_t>(v)];
    return v;
  };
  if (f.valve_count != b.pulses.on_time.size())
    return verdict(ValveFrameVerdict::wrong_valve_count);
  if (!(std::abs(f.period - period_) <= 1e-9 * period_)) {
    return verdict(ValveFrameVerdict::period_mismatch);
  }
  if (f.header.step <= last_advanced_) return verdict(ValveFrameVerdict::late);
  if (f.header.step > last_advanced_ + options_.max_steps_ahead)
    return verdict(ValveFrameVerdict::too_early);
  // A board keeps the newest frame only, as a real one executes its latest.
  if (b.has_frame && f.header.step < b.frame.header.step) return verdict(ValveFrameVerdict::late);
  b.frame = f;
  b.has_frame = true;
  if (f.fail_safe) ++b.counters.fail_safe_frames;
  return verdict(ValveFrameVerdict::applied);
}

std::span<const devices::PoseFrame> TablePlantCore::advance(Step k) {
  frames_.clear();
  const double t0 = static_cast<double>(k) * period_;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    const bool valves = b.has_frame && b.frame.header.step == k;
    for (std::size_t v = 0; v < b.pulses.on_time.size(); ++v) {
      b.pulses.on_time[v] = valves ? b.frame.on_time[v] : 0.0;
    }
    if (valves || (b.has_frame && b.frame.header.step < k)) b.has_frame = false;
    if (!valves) {
      ++b.counters.missing_steps;
      device_logger(kLogger)->debug("agent='{}' step={} no valve frame: valves closed", b.name, k);
    }

    const devices::BodyState s0 = b.state;
    b.state = b.plant.advance(s0, b.pulses);
    const devices::PeriodDisturbance d{
        b.plant.disturbance().constant_force + b.plant.last_random_force(),
        b.plant.disturbance().constant_torque};

    const auto& p = b.plant.parameters();
    TruthSample truth;
    truth.agent = static_cast<AgentId>(i);
    truth.step = k;
    truth.state = {s0.x, s0.y, s0.phi, s0.v_x, s0.v_y, s0.omega};
    truth.input = {p.mass * (b.state.v_x - s0.v_x) / period_ - d.force.x(),
                   p.mass * (b.state.v_y - s0.v_y) / period_ - d.force.y(),
                   p.inertia * (b.state.omega - s0.omega) / period_ - d.torque};
    bus_.publish(truth);

    if (options_.capture_between_steps && frames_per_step_ > 1) {
      const double h = period_ / frames_per_step_;
      devices::BodyState s = s0;
      for (int j = 1; j < frames_per_step_; ++j) {
        const double from = (j - 1) * h;
        for (std::size_t v = 0; v < b.pulses.on_time.size(); ++v) {
          b.sub.on_time[v] = std::clamp(b.pulses.on_time[v] - from, 0.0, h);
        }
        s = devices::integrate_period(b.sub_params, b.plant.thrust_error(), s, b.sub, d);
        frames_.push_back(measure(b, i, k, t0 + j * h, s));
      }
    }
  }
  last_advanced_ = k;
  return frames_;
}

}  // namespace smcpc::runtime
