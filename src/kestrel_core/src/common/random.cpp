#include "kestrel/common/random.hpp"

#include <cmath>

namespace kestrel {

namespace {
inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

uint64_t splitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void GaussianSource::reseed(uint64_t seed) {
  uint64_t sm = seed;
  for (uint64_t& w : s_) w = splitMix64(sm);  // never all zero: SplitMix64 is a bijection of distinct states
}

uint64_t GaussianSource::nextU64() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double GaussianSource::uniform() { return static_cast<double>(nextU64() >> 11) * 0x1.0p-53; }

namespace {

// The 128 layers of Doornik's ziggurat (ZIGNOR, "An improved ziggurat method
// to generate normal random samples", 2005): x_0 = V / f(R) (the base strip
// with the tail), x_1 = R, each x_i the edge of a layer of area V under
// f(x) = exp(-x^2 / 2), x_128 = 0; ratio_i = x_{i+1} / x_i. Immutable after
// its one construction (a function-local static: built once, thread-safe).
struct Ziggurat {
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;           // start of the tail
  static constexpr double kV = 9.91256303526217e-3;      // area of each layer
  double x[kLayers + 1];
  double ratio[kLayers];
  Ziggurat() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;
    x[1] = kR;
    x[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
  }
};

const Ziggurat& ziggurat() {
  static const Ziggurat table;
  return table;
}

}  // namespace

double GaussianSource::gaussian() {
  const Ziggurat& z = ziggurat();
  for (;;) {
    // One draw gives both the layer (its low 7 bits) and the uniform on
    // [-1, 1) (its top 53 bits): disjoint bits, so the two are independent.
    const uint64_t r = nextU64();
    const int i = static_cast<int>(r & 0x7F);
    const double u = 2.0 * (static_cast<double>(r >> 11) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < z.ratio[i]) return u * z.x[i];  // inside the layer's rectangle: 99.3 % of draws
    if (i == 0) {
      // The tail beyond R (Marsaglia 1964).
      double t, y;
      do {
        t = std::log(uniformOpen()) / Ziggurat::kR;
        y = std::log(uniformOpen());
      } while (-2.0 * y < t * t);
      return u < 0.0 ? t - Ziggurat::kR : Ziggurat::kR - t;
    }
    // The wedge between the rectangle and the curve: accept under f.
    const double x = u * z.x[i];
    const double f0 = std::exp(-0.5 * (z.x[i] * z.x[i] - x * x));
    const double f1 = std::exp(-0.5 * (z.x[i + 1] * z.x[i + 1] - x * x));
    if (f1 + uniform() * (f0 - f1) < 1.0) return x;
  }
}

double GaussianSource::uniformOpen() { return (static_cast<double>(nextU64() >> 11) + 0.5) * 0x1.0p-53; }

Eigen::Vector3d GaussianSource::gaussian3() {
  const double x = gaussian();
  const double y = gaussian();
  const double z = gaussian();
  return {x, y, z};
}

}  // namespace kestrel
