#include "kestrel/common/polynomial.hpp"

#include <stdexcept>
#include <string>

namespace kestrel {

namespace {

// The basis row into b (as many coefficients as b has entries).
template <typename Row>
void fillBasis(double t, int d, Row& b) {
  b.setZero();
  for (int k = d; k < b.size(); ++k) {
    double f = 1.0;  // k! / (k - d)!
    for (int j = 0; j < d; ++j) f *= static_cast<double>(k - j);
    double p = 1.0;
    for (int j = 0; j < k - d; ++j) p *= t;
    b[k] = f * p;
  }
}

}  // namespace

Polynomial::Polynomial(const Eigen::VectorXd& coefficients) : c_(coefficients) {
  if (c_.size() > kMaxCoefficients)
    throw std::invalid_argument("Polynomial: at most " + std::to_string(kMaxCoefficients) + " coefficients (got " +
                                std::to_string(c_.size()) + ")");
}

Eigen::RowVectorXd Polynomial::basis(double t, int d, int n) {
  Eigen::RowVectorXd b(n);
  fillBasis(t, d, b);
  return b;
}

double Polynomial::derivative(double t, int d) const {
  Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxCoefficients> b(c_.size());  // on the stack
  fillBasis(t, d, b);
  return b.dot(c_);
}

}  // namespace kestrel
