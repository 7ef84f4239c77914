// Test helpers for attitudes: the angle between two attitudes and a
// deterministic generator of random rotations and directions.
#pragma once
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

namespace attitude_test {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Rotation angle between two attitudes [rad], in [0, pi].
inline double angleBetween(const Quaterniond& a, const Quaterniond& b) {
  const Quaterniond e = a.conjugate() * b;
  return 2.0 * std::atan2(e.vec().norm(), std::abs(e.w()));
}

// Deterministic pseudo-random numbers (64-bit LCG).
struct Lcg {
  uint64_t s;
  double uniform() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
  // Uniform random rotation (Shoemake).
  Quaterniond rotation() {
    const double u1 = uniform(), u2 = uniform(), u3 = uniform();
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    return Quaterniond(b * std::cos(2 * M_PI * u3), a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2),
                       b * std::sin(2 * M_PI * u3));
  }
  Vector3d direction() {
    const double z = 2.0 * uniform() - 1.0, phi = 2.0 * M_PI * uniform(), r = std::sqrt(1.0 - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
};

}  // namespace attitude_test
