# Control hierarchy of the AR.Drone: gains and limits of every loop.
estimator:                    # onboard complementary filter on SO(3) with gyro-bias estimation ([multicopter_tutorial])
  source: imu_mocap           # imu (gyro + accelerometer) | imu_mocap (+ motion-capture attitude) | truth
  k_p: 0.05                   # accelerometer correction [rad/s]: small, the accelerometer reads thrust (not gravity) whenever the vehicle accelerates
  k_i: 0.026                  # gyro-bias gain [rad/s^2]: s^2 + (k_p + k_mocap) s + k_i (k_p + k_mocap) / k_p, critically damped at 1 rad/s
  k_mocap: 2.0                # motion-capture attitude correction [rad/s] (forwarded over the uplink)
  accel_gate: 0.15            # use the accelerometer only when | |a|/g - 1 | < gate
attitude:                     # onboard attitude loop (1 kHz): `law` flies, every law keeps its gains
  law: quaternion_pd          # quaternion_pd | euler_pid | backstepping | sliding_mode | geometric | reduced_attitude | indi
  quaternion_pd: {natural_frequency: [18.0, 18.0, 6.0], damping: [0.8, 0.8, 0.9], max_rate: [6.0, 6.0, 3.0]}   # rad/s, -, rad/s
  euler_pid: {kp: [0.4, 0.4, 0.115], ki: [0.05, 0.05, 0.02], kd: [0.045, 0.045, 0.035], integral_limit: [0.1, 0.1, 0.1]}   # flight gains; [ardrone_backstepping] table 2's (rig) are in config/scenarios/ardrone_rig.yaml
  backstepping: {c_angle: [14, 14, 5], c_rate: [14, 14, 5]}   # k1 k3 k5 / k2 k4 k6 [1/s]: flight gains (s^2 + (c1+c2) s + c1 c2 + 1: 14 rad/s, critically damped); the seed's table 3 in ardrone_rig.yaml
  sliding_mode: {lambda: [8, 8, 4], gain: [30, 30, 10], boundary_layer: [0.5, 0.5, 0.5]}   # [1/s], [rad/s^2], [rad/s] (0 = sign)
  geometric: {natural_frequency: [16, 16, 6], damping: [0.9, 0.9, 0.9]}
  reduced_attitude: {tilt_time_constant: 0.12, yaw_time_constant: 0.4, rate_time_constant: [0.03, 0.03, 0.06], max_rate: [6.0, 6.0, 3.0]}   # [s]
  # Incremental NDI ([smeur2016], torque form): nu from the PD (quaternion_pd's shape), the increment J (nu - w_dot_f) on the
  # achieved torque tau_f; both through one second-order low-pass (filter_frequency [rad/s], filter_damping). actuator:
  # rotor_speed (measured, k_F w^2 through the mixer) | model (commanded thrusts through a first-order actuator_time_constant [s] lag).
  # thrust_increment ([tal2021], onboard): off | collective (accelerometer along body z) | vector (thrust_vector_yaw mode).
  indi: {natural_frequency: [18.0, 18.0, 6.0], damping: [0.8, 0.8, 0.9], max_rate: [6.0, 6.0, 3.0], filter_frequency: 50.0, filter_damping: 0.7,
         actuator: rotor_speed, actuator_time_constant: 0.02, thrust_increment: off}
position:                     # PD + gravity compensation (offboard)
  rate_hz: 100.0
  law: nonlinear               # nonlinear (thrust vector, [me425_hw2]/[multicopter_tutorial]) | linear_hover ([schoellig2021]/[mishra2017] small-angle PD)
  setpoint_mode: attitude_thrust   # attitude_thrust (quaternion + collective) | thrust_vector_yaw
  natural_frequency: [2.2, 2.2, 3.0]     # x, y, z [rad/s]
  damping: [0.9, 0.9, 0.9]
  max_horizontal_accel: 6.0
  max_up_accel: 6.0
  max_down_accel: 5.0
  max_tilt_deg: 35.0
  flatness_feed_forward: true   # body rate and angular acceleration of the planned attitude ([multicopter_tutorial])
  drag_feed_forward: true       # rotor drag along the plan (Faessler et al., RA-L 2018), with the vehicle's rotor_drag on
  # Disturbance observer: cancel the predictor's model-error estimate (its
  # alpha-beta-gamma acceleration state: wind, mass or thrust error),
  # low-passed with the time constant. On: hovering in a steady 3 m/s
  # crosswind (steady_wind_hover.yaml, 0.5 mm motion-capture noise) the
  # vehicle holds 15 mm mean error instead of drifting 430 mm downwind (the
  # drag over kp), at 11 % more rotor-thrust jitter (0.050 vs 0.045 N sd)
  # with the 0.4 s low-pass (0.05 s: about twice the jitter).
  disturbance_compensation: true
  disturbance_time_constant: 0.4    # [s]
  # The estimate lags a changing disturbance (observer ramp lag beta T / gamma
  # = 30 ms at 200 Hz, the low-pass, the 10 ms motion-capture delay, the
  # uplink): it is extrapolated along its rate (low-passed with the second
  # time constant) by the lead (core disturbance_filter.hpp).
  disturbance_rate_time_constant: 0.3   # [s]
  disturbance_lead_s: 0.0               # [s]
  integral_gain: [0.0, 0.0, 3.0]   # Ki [1/s^3]: vertical only (weight errors); horizontal integral winds up in go-to steps
  integral_limit: [0.5, 0.5, 1.0]  # |int e| [m s]: Ki z x limit = 3 m/s^2 covers a 30 % weight error
esc:                          # per-rotor speed loop (1 kHz)
  mode: speed                 # open_loop (static map, as a stock ESC) | speed (PI on rotor speed) | thrust (PI on estimated thrust)
  watchdog_timeout_s: 0.05    # no thrust setpoint for this long -> failsafe
  failsafe: descend           # stop (motors off) | idle | descend (the last setpoint, ramped to
                              # descent_thrust_ratio of it over descent_ramp_s; motors off descent_s after the trip)
  descent_thrust_ratio: 0.97  # about -0.3 m/s^2 from hover: a second of link loss costs ~0.1 m and 0.24 m/s
  descent_ramp_s: 0.3
  descent_s: 3.0              # then stop: from a 1 m hover the ground comes at ~2.76 s, 0.77 m/s
  # The ESC's own identification (static thrust test). It never reads the
  # simulator's truth; a scenario's `truth:` factors move the simulator away
  # from it.
  thrust_coefficient: 5.7231e-6
  speed_per_command: 0.724
  speed_at_zero_command: 125.9
  command_min: 5.0
  command_max: 500.0
  kp: 1.4                     # [n per rad/s]
  ki: 70.0                    # [n per rad]
  idle_command: 5.0
  time_constant_up: 0.02          # the speed loop's reference model (desired response)
  time_constant_down: 0.02
  motor_time_constant: 0.02     # identified motor lag [s]: feed-forward inverts it along the reference
  # Thrust mode ([multicopter_tutorial]): thrust estimated online from rotor speed and
  # electrical power, PI on it around the speed loop above. The ESC's own
  # constants: torque_coefficient is identified with thrust_coefficient on a
  # static thrust stand (zero airspeed); the blade and momentum constants
  # are the propeller's data (radius, chord, lift slope: K = 1/2 N_b rho c
  # R^2 C_la); the motor constants are a bench measurement (winding
  # resistance, rotor inertia) and the ESC's own supply scaling.
  thrust_model:
    torque_coefficient: 1.7169e-7   # static k_M [N m s^2]
    rotor_radius: 0.1               # [m]
    air_density: 1.225              # [kg/m^3]
    blade_lift_constant: 6.98e-4    # K [N per (rad/s * m/s)]
    induced_power_factor: 1.15      # kappa
    volts_per_command: 0.0222       # [V per command unit]
    voltage_max: 11.1               # [V]
    resistance: 1.0955949304        # [ohm]
    friction: 1.0e-7                # [N m s/rad]
    rotor_inertia: 1.85e-5          # [kg m^2]
    filter_time_constant: 0.02      # H: two stages on the power residual and kinetic energy [s]
    observer_time_constant: 0.2     # how fast the axial-velocity estimate follows the residual [s]
    acceleration_gate: 3.0          # estimate held while |J_r w w_dot| (filtered) exceeds this [W]
    axial_velocity_limit: 10.0      # [m/s]
    min_speed: 100.0                # below: inflow estimate held [rad/s]
    min_voltage: 1.0                # [V]
    kp: 0.0                         # thrust PI [rad/s per N]
    ki: 1000.0                      # [rad/s per N s]
predictor:                    # latency compensation (offboard)
  thrust_time_constant: 0.03
  attitude_time_constant: 0.06
  # The onboard loop follows a feed-forward turn (the flatness body rate)
  # without most of that lag: the response model steers to the command
  # advanced by (0.06 - 0.013) omega_ff. The 13 ms left is the feed-forward
  # torque going through the rotors' 20 ms speed-loop response, partly
  # corrected by the attitude PD. Identified with the command-response
  # latency estimator that the echo measurement replaced (issue 16), on the
  # figure-eight at the shipped 15 ms, then checked at 0-100 ms.
  attitude_feedforward_lag: 0.013
  reorder_depth: 16           # late measurements slotted in up to 16 fusions back (80 ms at 200 Hz)
  # The onboard IMU as telemetry (latency.telemetry_delay_s late): integrated
  # over the span it covers instead of the response model, the model error
  # then learnt from measured vs modelled acceleration. Off: the AR.Drone
  # setup of the seeds sends no IMU telemetry to the ground station.
  imu_telemetry: false
  imu_bias_time_constant: 0.01  # [s]: fast; the IMU is precise (slower learning left the [mishra2017] gust longer uncancelled)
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
  fence_max: [5.0, 5.0, 8.0]   # 8 m: room for [mishra2017]'s helix (climbs 4.9 m)
