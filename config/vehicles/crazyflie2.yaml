# Bitcraze Crazyflie 2.0 nano quadrotor, "x" frame.
# Source: J. Foerster, "System Identification of the Crazyflie 2.0 Nano
# Quadrocopter", BSc thesis, ETH Zurich, 2015 (mass, inertia, thrust and
# torque coefficients, PWM -> rotor speed map); the same numbers are used by
# the CrazyS simulator (G. Silano et al., MED 2018). Rotor inertia and motor
# lag are not identified there: assumed values, marked below.
name: crazyflie2
mass: 0.028                  # [kg]
gravity: 9.81
inertia:
  xx: 1.657171e-5
  yy: 1.6655602e-5
  zz: 2.9261652e-5
thrust_coefficient: 1.28192e-8    # [N s^2]
torque_coefficient: 7.6460e-11    # 0.005964552 m x k_F [N m s^2]
rotor_inertia: 1.0e-8             # assumed (46 mm propeller)
# Motors 0.046 m from the centre at 45 degrees ("x"): rotor 1 front-right
# (cw), 2 back-right (ccw), 3 back-left (cw), 4 front-left (ccw).
rotors:
  - {position: [0.032527, -0.032527, 0.0], spin: -1}
  - {position: [-0.032527, -0.032527, 0.0], spin: 1}
  - {position: [-0.032527, 0.032527, 0.0], spin: -1}
  - {position: [0.032527, 0.032527, 0.0], spin: 1}
motor:
  # 16-bit PWM command: w = 0.04076521 PWM + 380.8359 rad/s (Foerster 2015).
  speed_per_command: 0.04076521
  speed_at_zero_command: 380.8359
  command_min: 1000.0
  command_max: 65535.0
  time_constant_up: 0.015        # assumed
  time_constant_down: 0.015      # assumed
# Secondary aerodynamics (aerodynamics.hpp), off unless a scenario switches
# them on. Rotor drag: c_rd = 1.025e-6 N per (rad/s * m/s), a common
# Crazyflie figure (issue 16); at hover 4 c_rd w_h = 9.5e-3 N/(m/s), a linear
# drag of 0.34 /s on the 28 g vehicle. The other effects have no identified
# figures for this vehicle.
aerodynamics:
  rotor_drag:
    enabled: false
    coefficient: 1.025e-6
