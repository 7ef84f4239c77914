#include "kestrel/common/param_check.hpp"

namespace kestrel {

std::string ParamCheck::summary() const {
  std::ostringstream os;
  for (size_t i = 0; i < errors_.size(); ++i) os << (i ? "; " : "") << errors_[i];
  return os.str();
}

void ParamCheck::fail(const std::string& field, const std::string& why) { errors_.push_back(name(field) + ": " + why); }

bool ParamCheck::finite(const std::string& field, double v) {
  if (std::isfinite(v)) return true;
  fail(field, "must be a finite number (got " + std::to_string(v) + ")");
  return false;
}

bool ParamCheck::positive(const std::string& field, double v) {
  if (!finite(field, v)) return false;
  if (v > 0.0) return true;
  std::ostringstream os;
  os << "must be > 0 (got " << v << ")";
  fail(field, os.str());
  return false;
}

bool ParamCheck::nonNegative(const std::string& field, double v) {
  if (!finite(field, v)) return false;
  if (v >= 0.0) return true;
  std::ostringstream os;
  os << "must be >= 0 (got " << v << ")";
  fail(field, os.str());
  return false;
}

bool ParamCheck::inRange(const std::string& field, double v, double lo, double hi) {
  if (!finite(field, v)) return false;
  if (v >= lo && v <= hi) return true;
  std::ostringstream os;
  os << "must be in [" << lo << ", " << hi << "] (got " << v << ")";
  fail(field, os.str());
  return false;
}

bool ParamCheck::finite(const std::string& field, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  if (m.allFinite()) return true;
  fail(field, "must contain only finite numbers");
  return false;
}

void ParamCheck::merge(const ParamCheck& other) {
  for (const std::string& e : other.errors_) errors_.push_back(prefix_.empty() ? e : prefix_ + "." + e);
}

}  // namespace kestrel
