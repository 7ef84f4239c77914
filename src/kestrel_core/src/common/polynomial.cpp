#include "kestrel/common/polynomial.hpp"

namespace kestrel {

Eigen::RowVectorXd Polynomial::basis(double t, int d, int n) {
  Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(n);
  for (int k = d; k < n; ++k) {
    double f = 1.0;  // k! / (k - d)!
    for (int j = 0; j < d; ++j) f *= static_cast<double>(k - j);
    double p = 1.0;
    for (int j = 0; j < k - d; ++j) p *= t;
    b[k] = f * p;
  }
  return b;
}

double Polynomial::derivative(double t, int d) const {
  return basis(t, d, static_cast<int>(c_.size())).dot(c_);
}

}  // namespace kestrel
