# Parrot AR.Drone as measured in seed 002 (table 1, eq. 3, eq. 16-19).
# Frame: "+" configuration as in seed 002 eq. 9, converted to body FLU:
# rotor 1 front, 2 right, 3 back, 4 left; rotors 1 and 3 turn clockwise seen
# from above, 2 and 4 counter-clockwise (tau_z = d/b (T1 + T3 - T2 - T4)).
name: ardrone
mass: 0.335                 # [kg]
gravity: 9.81               # [m/s^2]
inertia:                    # principal moments [kg m^2]
  xx: 1.8e-3
  yy: 1.8e-3
  # Seed 002 gives Izz = 4.7e-3, which breaks the triangle inequality
  # Izz <= Ixx + Iyy = 3.6e-3 that every real body obeys (equality only for a
  # perfectly flat one). We keep Ixx, Iyy and take Izz = 3.2e-3, the same
  # ratio Izz / (Ixx + Iyy) = 0.89 as seed 003's quadrotor (0.72 / 0.81).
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
  # Command n in [5, 500] -> w = 0.724 n + 125.9 rad/s (seed 002 eq. 3);
  # n = 5 gives the seed's minimum thrust 0.096 N.
  speed_per_command: 0.724
  speed_at_zero_command: 125.9
  command_min: 5.0
  command_max: 500.0
  # The seeds give no motor lag for the AR.Drone; 20 ms first-order (44 ms
  # 10-90 % rise) is in line with seed 004's "rise times around 50 ms".
  time_constant_up: 0.020
  time_constant_down: 0.020
