// One ESC speed loop per rotor: per-rotor thrust setpoints and measured
// rotor speeds in, motor commands out.
#pragma once
#include <vector>

#include "kestrel/esc_speed_loop.hpp"
#include "kestrel/loop_messages.hpp"

namespace kestrel {

class EscBank {
 public:
  EscBank(const EscSpeedParams& p, size_t rotors, double dt) : loops_(rotors, EscSpeedLoop(p)), dt_(dt) {}

  Eigen::VectorXd update(const RotorThrustSetpoint& sp, const Eigen::VectorXd& rotor_speeds);
  const std::vector<EscOutput>& outputs() const { return last_; }

 private:
  std::vector<EscSpeedLoop> loops_;
  std::vector<EscOutput> last_;
  double dt_;
};

}  // namespace kestrel
