#include "kestrel/esc_bank.hpp"

namespace kestrel {

Eigen::VectorXd EscBank::update(const RotorThrustSetpoint& sp, const Eigen::VectorXd& speeds) {
  const Eigen::Index n = static_cast<Eigen::Index>(loops_.size());
  Eigen::VectorXd cmd(n);
  last_.resize(loops_.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool have = sp.thrust.size() == n;
    last_[static_cast<size_t>(i)] =
        loops_[static_cast<size_t>(i)].update(have ? sp.thrust[i] : 0.0, speeds[i], sp.armed && have, dt_);
    cmd[i] = last_[static_cast<size_t>(i)].command;
  }
  return cmd;
}

}  // namespace kestrel
