#pragma once
// Private to smcpc_devices: seeded random numbers that are the same on every
// platform. std::mt19937_64 is fully specified by the standard, but
// std::normal_distribution and std::uniform_real_distribution are not
// (libstdc++ and libc++ give different streams), so the two transforms are
// written here.

#include <cmath>
#include <numbers>
#include <random>

namespace smcpc::devices::detail {

/// Uniform on [0, 1): the top 53 bits of one engine draw.
inline double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

/// Standard normal by Box-Muller from two uniforms (one value per call, so the
/// stream position depends only on the number of calls).
inline double standard_normal(std::mt19937_64& engine) {
  const double u1 = 1.0 - uniform01(engine);  // (0, 1]: the log stays finite
  const double u2 = uniform01(engine);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace smcpc::devices::detail
