// Polynomial (common/polynomial.hpp): evaluation gives exactly the number the
// heap basis row gives (the trajectories' logs must not change by a bit),
// allocates nothing, and the coefficient count is bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "kestrel/common/polynomial.hpp"
#include "kestrel_nodes/alloc_counter.hpp"

using kestrel::Polynomial;

TEST(Polynomial, DerivativeIsExactlyTheBasisRowTimesTheCoefficients) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coefficient(-10.0, 10.0), time(-2.0, 30.0);
  for (int n = 1; n <= Polynomial::kMaxCoefficients; ++n) {
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) c[i] = coefficient(rng);
    const Polynomial p(c);
    for (int sample = 0; sample < 50; ++sample) {
      const double t = time(rng);
      for (int d = 0; d <= 6; ++d) {
        const double expected = Polynomial::basis(t, d, n).dot(c);
        ASSERT_EQ(p.derivative(t, d), expected) << n << " coefficients, derivative " << d << " at t = " << t;
      }
    }
  }
}

TEST(Polynomial, EvaluatesWithoutAllocating) {
  Eigen::VectorXd c(8);
  c << 1, -2, 3, -4, 5, -6, 7, -8;
  const Polynomial p(c);
  namespace alloc = kestrel_nodes::alloc;
  double sum = 0.0;
  const uint64_t before = alloc::count();
  {
    alloc::ArmedScope armed;
    for (int k = 0; k < 1000; ++k)
      for (int d = 0; d <= 4; ++d) sum += p.derivative(0.001 * k, d);
  }
  EXPECT_EQ(alloc::count() - before, 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(Polynomial, RefusesMoreCoefficientsThanItsBound) {
  EXPECT_NO_THROW(Polynomial(Eigen::VectorXd::Ones(Polynomial::kMaxCoefficients)));
  try {
    Polynomial p(Eigen::VectorXd::Ones(Polynomial::kMaxCoefficients + 1));
    FAIL() << "17 coefficients accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most 16 coefficients (got 17)"), std::string::npos) << e.what();
  }
}
