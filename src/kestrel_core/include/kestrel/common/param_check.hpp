// Collects parameter errors that name the field and the limit it broke.
// Every parameter struct of the core library has a validate() that fills one
// of these; nodes and the batch runner refuse to start while it is not empty.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace kestrel {

class ParamCheck {
 public:
  explicit ParamCheck(std::string prefix = "") : prefix_(std::move(prefix)) {}

  bool ok() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }
  std::string summary() const;

  void fail(const std::string& field, const std::string& why);
  bool finite(const std::string& field, double v);
  bool positive(const std::string& field, double v);
  bool nonNegative(const std::string& field, double v);
  bool inRange(const std::string& field, double v, double lo, double hi);
  bool finite(const std::string& field, const Eigen::Ref<const Eigen::MatrixXd>& m);

  // Merge errors of a nested struct checked with its own prefix (this
  // check's prefix goes in front of it).
  void merge(const ParamCheck& other);

 private:
  std::string name(const std::string& field) const { return prefix_.empty() ? field : prefix_ + "." + field; }
  std::string prefix_;
  std::vector<std::string> errors_;
};

}  // namespace kestrel
