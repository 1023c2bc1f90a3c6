#include "smcpc/devices/pulses.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smcpc::devices {
namespace {

void check_period(double period) {
  if (!std::isfinite(period) || period <= 0.0) {
    throw std::invalid_argument("valve pulses: period " + std::to_string(period) +
                                " [s] must be finite and > 0");
  }
}

void check_size(std::size_t got, const ThrusterLayout& layout, const char* what) {
  if (got != layout.thrusters.size()) {
    throw std::invalid_argument(std::string("valve pulses: ") + what + " has " +
                                std::to_string(got) + " entries but the layout has " +
                                std::to_string(layout.thrusters.size()) + " thrusters");
  }
}

}  // namespace

double shape_on_time(double requested_on_time, double min_pulse, double period) {
  if (!std::isfinite(requested_on_time) || requested_on_time <= 0.0) return 0.0;
  double t = std::min(requested_on_time, period);
  if (t < 0.5 * min_pulse) {
    t = 0.0;
  } else if (t < min_pulse) {
    t = min_pulse;
  }
  return std::clamp(t, 0.0, period);
}

void modulate_pulses(std::span<const double> valve_force, const ThrusterLayout& layout,
                     double period, ValvePulses& out) {
  check_period(period);
  check_size(valve_force.size(), layout, "valve_force");
  out.period = period;
  out.on_time.resize(valve_force.size());
  for (std::size_t i = 0; i < valve_force.size(); ++i) {
    const Thruster& t = layout.thrusters[i];
    out.on_time[i] = shape_on_time(valve_force[i] / t.force * period, t.min_pulse, period);
  }
}

ValvePulses modulate_pulses(std::span<const double> valve_force, const ThrusterLayout& layout,
                            double period) {
  ValvePulses out;
  modulate_pulses(valve_force, layout, period, out);
  return out;
}

ValvePulses modulate_pulses(const AllocationResult& allocation, const ThrusterLayout& layout,
                            double period) {
  return modulate_pulses(std::span<const double>(allocation.valve_force), layout, period);
}

Eigen::Vector3d mean_body_wrench(const ValvePulses& pulses, const ThrusterLayout& layout) {
  check_period(pulses.period);
  check_size(pulses.on_time.size(), layout, "on_time");
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < pulses.on_time.size(); ++i) {
    w += pulses.on_time[i] / pulses.period * thruster_wrench(layout.thrusters[i]);
  }
  return w;
}

}  // namespace smcpc::devices
