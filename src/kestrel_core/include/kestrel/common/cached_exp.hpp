// exp(x) for a loop whose argument (a decay -dt / tau over a fixed tick) is
// nearly always the one of the tick before: std::exp runs again only when
// the argument changes, so a 1 kHz filter pays for one exponential per
// change of dt or tau instead of one per tick. The value is the one
// std::exp(x) gives, bit for bit (the same argument is compared exactly).
#pragma once
#include <cmath>
#include <limits>

namespace kestrel {

class CachedExp {
 public:
  double operator()(double x) {
    if (!(x == x_)) {  // also when x or the cached argument is NaN
      x_ = x;
      value_ = std::exp(x);
    }
    return value_;
  }

 private:
  double x_{std::numeric_limits<double>::quiet_NaN()};
  double value_{std::numeric_limits<double>::quiet_NaN()};
};

}  // namespace kestrel
