# The 4.5 kg quadrotor of [me425_hw2] (table I: m = 4.5 kg, Ixx = Iyy = 0.405,
# Izz = 0.72 kg m^2), "x" frame. [me425_hw2] gives no rotor data: arm length,
# coefficients and motor lag below are assumptions for a vehicle of this size
# (15-inch propellers, thrust-to-weight 2, k_M / k_F = 0.016 m).
name: heavy_quad
mass: 4.5
gravity: 9.81
inertia:
  xx: 0.405
  yy: 0.405
  zz: 0.72
thrust_coefficient: 6.13e-5     # assumed: 4 x 6.13e-5 x 600^2 = 88 N = 2 x weight
torque_coefficient: 9.8e-7      # assumed: 0.016 m x k_F
rotor_inertia: 6.0e-4           # assumed
# 0.45 m arms at 45 degrees: rotor 1 front-right (cw), 2 back-right (ccw),
# 3 back-left (cw), 4 front-left (ccw).
rotors:
  - {position: [0.318198, -0.318198, 0.0], spin: -1}
  - {position: [-0.318198, -0.318198, 0.0], spin: 1}
  - {position: [-0.318198, 0.318198, 0.0], spin: -1}
  - {position: [0.318198, 0.318198, 0.0], spin: 1}
motor:
  # Normalised throttle u in [0.05, 1]: w = 600 u rad/s.
  speed_per_command: 600.0
  speed_at_zero_command: 0.0
  command_min: 0.05
  command_max: 1.0
  time_constant_up: 0.05        # assumed: larger rotors, slower
  time_constant_down: 0.05
