// Seeded pseudo-random source for the sensor and wind models.
//
// Reproducible run to run and across machines: the uniform stream is
// xoshiro256** (Blackman & Vigna 2018) with its 256-bit state filled from the
// 64-bit seed by SplitMix64, as its authors recommend; uniforms take the top
// 53 bits; normals come from Doornik's 128-layer ziggurat (ZIGNOR, 2005: one
// 64-bit draw per normal in 99.3 % of calls, no logarithm; it replaced the
// Marsaglia polar method, whose log per pair was an eighth of a full-stack
// batch run). Everything is integer arithmetic plus +, *, / and sqrt, which
// IEEE 754 makes exact-rounded, and std::exp / std::log in the layer table
// and the rare wedge and tail draws (correctly rounded in glibc for all
// practical inputs), so the same seed gives the same numbers with any
// compiler and standard library (std::normal_distribution does not: its
// algorithm is implementation-defined).
//
// Each model owns one GaussianSource seeded from its own parameters, so
// switching one model on or off never shifts another model's stream.
#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace kestrel {

// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit mixer, used for seeding.
uint64_t splitMix64(uint64_t& state);

class GaussianSource {
 public:
  explicit GaussianSource(uint64_t seed = 0) { reseed(seed); }

  // Restarts the stream exactly as a new GaussianSource(seed) would.
  void reseed(uint64_t seed);

  uint64_t nextU64();          // xoshiro256**, uniform on [0, 2^64)
  double uniform();            // uniform on [0, 1), multiples of 2^-53
  double uniformOpen();        // uniform on (0, 1): odd multiples of 2^-54, never 0 (for a log)
  double gaussian();           // standard normal N(0, 1)
  Eigen::Vector3d gaussian3(); // three independent N(0, 1), x then y then z

 private:
  uint64_t s_[4];
};

}  // namespace kestrel
