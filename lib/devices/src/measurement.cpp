#include "smcpc/devices/measurement.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gaussian_source.hpp"

namespace smcpc::devices {
namespace {

void check_sigma(double sigma, const char* name, const char* unit) {
  if (!std::isfinite(sigma) || sigma < 0.0) {
    throw std::invalid_argument(std::string("measurement noise: ") + name + " " +
                                std::to_string(sigma) + " " + unit + " must be finite and >= 0");
  }
}

}  // namespace

ViconModel::ViconModel(MeasurementNoise noise) : noise_(noise), engine_(noise.seed) {
  check_sigma(noise_.sigma_x, "sigma_x", "[m]");
  check_sigma(noise_.sigma_y, "sigma_y", "[m]");
  check_sigma(noise_.sigma_phi, "sigma_phi", "[rad]");
  const double p = noise_.dropout_probability;
  if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
    throw std::invalid_argument("measurement noise: dropout_probability " + std::to_string(p) +
                                " must be in [0, 1]");
  }
}

std::optional<Pose3> ViconModel::measure(const BodyState& state) {
  // uniform01 is in [0, 1): p = 0 never drops, p = 1 always does.
  const bool dropped = detail::uniform01(engine_) < noise_.dropout_probability;
  const double nx = detail::standard_normal(engine_);
  const double ny = detail::standard_normal(engine_);
  const double nphi = detail::standard_normal(engine_);
  if (dropped) return std::nullopt;
  return Pose3{state.x + noise_.sigma_x * nx, state.y + noise_.sigma_y * ny,
               state.phi + noise_.sigma_phi * nphi};
}

}  // namespace smcpc::devices
