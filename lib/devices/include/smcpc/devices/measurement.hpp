#pragma once
// The VICON motion-capture model (section 5.1): cameras above the table see
// the markers and report the pose of one ABS, with noise and the occasional
// occluded frame.
//
//   measured = (x + n_x, y + n_y, phi + n_phi),  n_* ~ N(0, sigma_*^2)
//   independent per frame; a frame is lost with probability
//   dropout_probability, independently of the others.
//
// Randomness: one std::mt19937_64 seeded with MeasurementNoise::seed; every
// frame takes four draws (dropout first, then x, y, phi) even when it is
// dropped, so the same seed gives the same frames and losing a frame does not
// shift the noise of later ones.

#include <cstdint>
#include <optional>
#include <random>

#include "smcpc/devices/table.hpp"

namespace smcpc::devices {

/// Pose as VICON reports it, inertial frame.
struct Pose3 {
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double phi = 0.0;  ///< [rad], not wrapped (as the body state)
};

/// Defaults: a perfect camera (no noise, no dropouts).
struct MeasurementNoise {
  double sigma_x = 0.0;              ///< [m], >= 0
  double sigma_y = 0.0;              ///< [m], >= 0
  double sigma_phi = 0.0;            ///< [rad], >= 0
  double dropout_probability = 0.0;  ///< [-], in [0, 1]
  std::uint64_t seed = 0;            ///< seeds the std::mt19937_64
};

class ViconModel {
 public:
  /// Throws std::invalid_argument naming the value if a sigma is not finite
  /// or < 0, or dropout_probability is not in [0, 1].
  explicit ViconModel(MeasurementNoise noise = {});

  /// One frame: the noisy pose, or std::nullopt when the frame is occluded.
  std::optional<Pose3> measure(const BodyState& state);

  const MeasurementNoise& noise() const { return noise_; }

 private:
  MeasurementNoise noise_;
  std::mt19937_64 engine_;
};

}  // namespace smcpc::devices
