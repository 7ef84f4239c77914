# Parrot AR.Drone as measured in [ardrone_backstepping] (table 1, eq. 3, eq. 16-19).
# Frame: "+" configuration as in [ardrone_backstepping] eq. 9, converted to body FLU:
# rotor 1 front, 2 right, 3 back, 4 left; rotors 1 and 3 turn clockwise seen
# from above, 2 and 4 counter-clockwise (tau_z = d/b (T1 + T3 - T2 - T4)).
name: ardrone
mass: 0.335                 # [kg]
gravity: 9.81               # [m/s^2]
inertia:                    # principal moments [kg m^2]
  xx: 1.8e-3
  yy: 1.8e-3
  # [ardrone_backstepping] gives Izz = 4.7e-3, which breaks the triangle inequality
  # Izz <= Ixx + Iyy = 3.6e-3 that every real body obeys (equality only for a
  # perfectly flat one). We keep Ixx, Iyy and take Izz = 3.2e-3, the same
  # ratio Izz / (Ixx + Iyy) = 0.89 as [me425_hw2]'s quadrotor (0.72 / 0.81).
  zz: 3.2e-3
thrust_coefficient: 5.7231e-6   # b, T = b w^2 [N s^2]
torque_coefficient: 1.7169e-7   # d, Q = d w^2 [N m s^2]
rotor_inertia: 1.85e-5          # J_r [kg m^2]
arm_length: 0.18                # L [m]; used by the rotor list below
rotors:                         # position [m] in body FLU, spin +1 ccw / -1 cw from above
  - {position: [0.18, 0.0, 0.0], spin: -1}
  - {position: [0.0, -0.18, 0.0], spin: 1}
  - {position: [-0.18, 0.0, 0.0], spin: -1}
  - {position: [0.0, 0.18, 0.0], spin: 1}
motor:
  # Motor model: ideal | first_order | electromechanical (motor_model.hpp).
  # Change this one key to switch; the blocks of every type stay below.
  type: first_order
  # Command n in [5, 500] -> w = 0.724 n + 125.9 rad/s ([ardrone_backstepping] eq. 3);
  # n = 5 gives the seed's minimum thrust 0.096 N. Static map of `ideal` and
  # `first_order`.
  speed_per_command: 0.724
  speed_at_zero_command: 125.9
  command_min: 5.0
  command_max: 500.0
  # first_order: the seeds give no motor lag for the AR.Drone; 20 ms (44 ms
  # 10-90 % rise) is in line with [multicopter_tutorial]'s "rise times around 50 ms".
  time_constant_up: 0.020
  time_constant_down: 0.020
  # electromechanical: DC motor referred to the rotor shaft (gearbox folded
  # in), V = n * volts_per_command, i = (V - k_e w) / R,
  # J_r w_dot = k_e i - k_M w^2 - b w, with this file's k_M and J_r.
  # Not identified in the seeds; chosen as follows.
  #  - 3S LiPo: voltage_max = 11.1 V, reached at n = 500:
  #    volts_per_command = 11.1 / 500 = 0.0222 V.
  #  - k_e = k_t = 0.0175 V s/rad (no-load speed 11.1 / 0.0175 = 634 rad/s).
  #  - R from the seed's full-command point, static speed 0.724 * 500 + 125.9
  #    = 487.9 rad/s at V = 11.1 V: k_e (V - k_e w) / R = k_M w^2 + b w gives
  #    R = k_e (11.1 - k_e 487.9) / (k_M 487.9^2 + b 487.9)
  #      = 0.0175 * 2.561750 / 0.0409190 = 1.0955949304 ohm (exact to 1e-10).
  #  - b = 1e-7 N m s (friction 0.1 % of the aerodynamic load at 487.9 rad/s).
  #  Consequences (computed, not from the seed): hover (w_h = 378.89 rad/s)
  #  needs V = 8.176 V, n = 368.3 (the linear map says 349.4), i = 1.41 A,
  #  11.5 W electrical per rotor for 9.3 W shaft power (81 %); speed/command
  #  slope about 0.86 rad/s per unit near hover (0.724 in the seed's map);
  #  mechanical time constant J_r / (k_e^2 / R + 2 k_M w_h + b) = 45 ms at
  #  hover, close to [multicopter_tutorial]'s 50 ms rise time. n = 5 (0.111 V) turns the
  #  rotor at only 6.3 rad/s: the seed's affine map (125.9 rad/s at n = 0)
  #  is not the static map of a DC motor, and the two agree exactly only at
  #  n = 500. (Fitting both n = 500 and the hover point instead gives
  #  k_e = 0.012549 V s/rad, R = 1.5264 ohm, a 79 ms time constant.)
  electromechanical:
    volts_per_command: 0.0222   # [V per command unit] = 11.1 / 500
    voltage_max: 11.1           # [V]
    back_emf_constant: 0.0175   # k_e = k_t [V s/rad] = [N m/A]
    resistance: 1.0955949304    # R [ohm]
    friction: 1.0e-7            # b [N m s/rad]
    speed_max: 500.0            # [rad/s] hard limit, just above 487.9

# Secondary aerodynamics (aerodynamics.hpp, [multicopter_tutorial]), all off: the seeds give
# no numbers for them. The coefficients are estimates to start from, each
# with its assumption; switch an effect on with `enabled: true`.
# Propeller assumed for the AR.Drone: radius R = 0.1 m, 2 blades, tip chord
# c = 0.01 m, lift slope C_la = 5.7 /rad. Consistency: C_T = k_F / (rho A R^2)
# = 0.0149 (typical of small props), and [multicopter_tutorial]'s BEMT thrust
# T = 1/4 N_b rho c R^3 w^2 C_la (2 theta_tip - 2 lambda) reproduces k_F with
# a tip pitch of 9.6 deg at hover (lambda_i = v_i / (w R) = 0.086).
aerodynamics:
  rotor_drag:
    enabled: false
    # c_rd [N per (rad/s * m/s)]: F_i = -c_rd w_i v_horizontal. The RotorS
    # simulator's value for its Parrot Bebop / 10-inch-prop models (props of
    # the AR.Drone's size); at hover 4 c_rd w_h = 0.12 N/(m/s), i.e. a linear
    # drag of 0.36 /s on the 0.335 kg vehicle.
    coefficient: 8.06428e-5
  body_drag:
    enabled: false
    # c = 1/2 rho C_d A per body axis [N/(m/s)^2]: C_d = 1 on about 0.05 m^2
    # seen from the front and the side (indoor hull), C_d = 1.2 on about
    # 0.03 m^2 of fuselage seen from above (the rotor discs are the inflow
    # term's business).
    coefficient: [0.031, 0.031, 0.022]
  ground_effect:
    enabled: false
    rotor_radius: 0.1   # [m]
    max_gain: 1.5       # cap; Cheeseman-Bennett reaches it at h = 0.043 m
  axial_inflow:
    enabled: false
    # Blade element closed with momentum theory (rotor_inflow.hpp, [multicopter_tutorial]):
    # T = a w^2 - K w (v_i + v_c), T = 2 rho A v_i (v_i + v_c),
    # P = k_P w^3 + T (kappa v_i + v_c), with a and k_P set so that at zero
    # airspeed T = k_F w^2 and P = k_M w^3 exactly (this file's k_F, k_M).
    rotor_radius: 0.1           # R [m] (the propeller assumed above)
    air_density: 1.225          # rho [kg/m^3], sea level
    # K = 1/2 N_b rho c R^2 C_la = 0.5 * 2 * 1.225 * 0.01 * 0.1^2 * 5.7
    blade_lift_constant: 6.98e-4
    induced_power_factor: 1.15  # kappa, typical of small rotors
    # Consequences at hover (w_h = 378.89 rad/s, T = 0.8216 N, v_i = 3.27 m/s;
    # computed, not from the seeds): in a 2 m/s updraft at constant speed the
    # thrust rises 18.5 % (to 0.973 N) and the shaft power 2.4 %; at 4 m/s
    # 32.5 % and 4.2 %; climbing at 2 m/s the thrust falls 24 %. Induced power
    # is 3.1 W of the 9.3 W static shaft power (figure of merit 0.29).
