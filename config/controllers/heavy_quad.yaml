# Control hierarchy of the 4.5 kg quadrotor of [me425_hw2]: gains and limits of every loop.
# Attitude and position gains are natural frequencies (inertia- and
# mass-normalised), so they carry over; the ESC map and gains are per motor.
estimator:                    # onboard complementary filter on SO(3) with gyro-bias estimation ([multicopter_tutorial])
  source: imu_mocap           # imu (gyro + accelerometer) | imu_mocap (+ motion-capture attitude) | truth
  k_p: 0.05                   # accelerometer correction [rad/s]: small, the accelerometer reads thrust (not gravity) whenever the vehicle accelerates
  k_i: 0.026                  # gyro-bias gain [rad/s^2]: s^2 + (k_p + k_mocap) s + k_i (k_p + k_mocap) / k_p, critically damped at 1 rad/s
  k_mocap: 2.0                # motion-capture attitude correction [rad/s] (forwarded over the uplink)
  accel_gate: 0.15            # use the accelerometer only when | |a|/g - 1 | < gate
attitude:                     # onboard attitude loop (1 kHz): `law` flies, every law keeps its gains
  law: quaternion_pd          # quaternion_pd | euler_pid | backstepping | sliding_mode | geometric | reduced_attitude | indi
  quaternion_pd: {natural_frequency: [8.0, 8.0, 3.0], damping: [0.8, 0.8, 0.9], max_rate: [6.0, 6.0, 3.0]}   # rad/s, -, rad/s
  euler_pid: {kp: [17.78, 17.78, 5.111], ki: [0.9877, 0.9877, 0.3951], kd: [4.5, 4.5, 3.5], integral_limit: [0.1, 0.1, 0.1]}   # the AR.Drone's flight gains scaled by inertia and (8/18) in bandwidth
  backstepping: {c_angle: [6.22, 6.22, 2.22], c_rate: [6.22, 6.22, 2.22]}   # k1 k3 k5 / k2 k4 k6 [1/s]: flight gains (s^2 + (c1+c2) s + c1 c2 + 1: 14 rad/s, critically damped); the seed's table 3 in ardrone_rig.yaml
  sliding_mode: {lambda: [3.56, 3.56, 1.78], gain: [13.3, 13.3, 4.44], boundary_layer: [0.5, 0.5, 0.5]}   # [1/s], [rad/s^2], [rad/s] (0 = sign)
  geometric: {natural_frequency: [7.11, 7.11, 2.67], damping: [0.9, 0.9, 0.9]}
  reduced_attitude: {tilt_time_constant: 0.27, yaw_time_constant: 0.9, rate_time_constant: [0.0675, 0.0675, 0.135], max_rate: [6.0, 6.0, 3.0]}   # [s]
  # Incremental NDI ([smeur2016], torque form): nu from the PD (quaternion_pd's shape), the increment J (nu - w_dot_f) on the
  # achieved torque tau_f; both through one second-order low-pass (filter_frequency [rad/s], filter_damping). actuator:
  # rotor_speed (measured, k_F w^2 through the mixer) | model (commanded thrusts through a first-order actuator_time_constant [s] lag).
  # thrust_increment ([tal2021], onboard): off | collective (accelerometer along body z) | vector (thrust_vector_yaw mode).
  indi: {natural_frequency: [8.0, 8.0, 3.0], damping: [0.8, 0.8, 0.9], max_rate: [6.0, 6.0, 3.0], filter_frequency: 25.0, filter_damping: 0.7,
         actuator: rotor_speed, actuator_time_constant: 0.05, thrust_increment: off}
position:                     # PD + gravity compensation (offboard)
  rate_hz: 100.0
  law: nonlinear               # nonlinear (thrust vector, [me425_hw2]/[multicopter_tutorial]) | linear_hover ([schoellig2021]/[mishra2017] small-angle PD)
  setpoint_mode: attitude_thrust   # attitude_thrust (quaternion + collective) | thrust_vector_yaw
  natural_frequency: [1.5, 1.5, 2.0]     # x, y, z [rad/s]
  damping: [0.9, 0.9, 0.9]
  max_horizontal_accel: 6.0
  max_up_accel: 6.0
  max_down_accel: 5.0
  max_tilt_deg: 35.0
  flatness_feed_forward: true   # body rate and angular acceleration of the planned attitude ([multicopter_tutorial])
  drag_feed_forward: true       # rotor drag along the plan (Faessler et al., RA-L 2018), with the vehicle's rotor_drag on
  # Disturbance observer on (the predictor's model-error estimate
  # cancelled, low-passed), as for every shipped vehicle.
  disturbance_compensation: true
  disturbance_time_constant: 0.05   # [s]
  integral_gain: [0.0, 0.0, 0.0]   # Ki [1/s^3]: 0 = PD
esc:                          # per-rotor speed loop (1 kHz)
  mode: speed                 # open_loop (static map, as a stock ESC) | speed (PI on rotor speed)
  watchdog_timeout_s: 0.05    # no thrust setpoint for this long -> failsafe
  failsafe: descend           # stop (motors off) | idle | descend (the last setpoint, ramped to
                              # descent_thrust_ratio of it over descent_ramp_s; motors off descent_s after the trip)
  descent_thrust_ratio: 0.97  # about -0.3 m/s^2 from hover: a second of link loss costs ~0.1 m and 0.24 m/s
  descent_ramp_s: 0.3
  descent_s: 3.0              # then stop: from a 1 m hover the ground comes at ~2.76 s, 0.77 m/s
  # The ESC's own identification (static thrust test). It never reads the
  # simulator's truth; a scenario's `truth:` factors move the simulator away
  # from it.
  thrust_coefficient: 6.13e-05
  speed_per_command: 600
  speed_at_zero_command: 0
  command_min: 0.05
  command_max: 1
  kp: 0.00166667                   # [command per rad/s]: speed_per_command * kp = 1
  ki: 0.0333333                   # [command per rad]: kp / motor time constant
  idle_command: 0.05
  time_constant_up: 0.05          # the speed loop's reference model (desired response)
  time_constant_down: 0.05
  motor_time_constant: 0.05     # identified motor lag [s]: feed-forward inverts it along the reference
predictor:                    # latency compensation (offboard)
  thrust_time_constant: 0.03
  attitude_time_constant: 0.06
  # Filter gains from a noise model (core predictor/tracker_gains.hpp): the
  # steady-state Kalman filter on position, velocity and the disturbance
  # (model-error) acceleration at the motion capture's rate, for the
  # position noise of the motion capture and a white jerk of the
  # disturbance. At 200 Hz these give alpha 0.618, beta 0.292, gamma 0.069
  # (the hand-tuned 0.6 / 0.3 / 0.05 they replace were close to them).
  gains: kalman
  measurement_sigma_m: 0.0005   # [m] motion-capture position noise (the noisy scenarios' figure)
  disturbance_jerk_psd: 1000.0  # [m^2/s^5] how fast the disturbance may change (sqrt: 32 m/s^3 per sqrt(Hz))
  max_horizon_s: 0.5
supervisor:
  takeoff_height: 1.0
  climb_rate: 0.6             # [m/s]
  climb_accel: 1.0            # [m/s^2] takeoff reference acceleration/braking
  descent_rate: 0.4
  arrival_tolerance: 0.05
  yaw_arrival_tolerance: 0.1  # [rad] at_goal needs the yaw too
  landed_height: 0.03
  landed_time: 0.5
  fence_min: [-5.0, -5.0, 0.0]
  fence_max: [5.0, 5.0, 3.0]
