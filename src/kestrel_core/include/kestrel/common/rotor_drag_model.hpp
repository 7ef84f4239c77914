// Rotor drag as the controllers and the predictor model it: the linear,
// thrust-axis-free drag of Faessler, Franchi and Scaramuzza, "Differential
// flatness of quadrotor dynamics subject to rotor drag for accurate tracking
// of high-speed trajectories", IEEE RA-L 3(2), 2018 (the model behind
// rpg_quadrotor_control), with D = diag(d, d, 0):
//   m a = -m g e3 + T z_B - m d (v - (z_B . v) z_B)
// The simulator's rotor drag (aerodynamics.hpp (a)), F_i = -c_rd w_i v_hor,i
// summed over equal rotor speeds w_i = sqrt(T / (n k_F)), gives
//   d = c_rd sum(w_i) / m = c_rd sqrt(n T / k_F) / m,
// i.e. the coefficient grows with the square root of the thrust (the hub
// offsets' omega x r term and unequal rotor speeds are left out).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel {

struct RotorDragModel {
  double coefficient{0.0};         // c_rd [N per (rad/s * m/s)]; 0: no drag modelled
  double thrust_coefficient{1.0};  // k_F [N s^2]
  int rotors{4};
  double mass{1.0};                // [kg]

  bool active() const { return coefficient > 0.0; }
  // d at collective thrust T [1/s].
  double linearCoefficient(double thrust) const;
  // The drag acceleration -d (v - (z_B . v) z_B) at thrust T along body z
  // z_body (world), for velocity v relative to the air (world) [m/s^2].
  Eigen::Vector3d acceleration(double thrust, const Eigen::Vector3d& z_body, const Eigen::Vector3d& velocity) const;
};

}  // namespace kestrel
