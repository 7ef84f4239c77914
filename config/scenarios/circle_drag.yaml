# Issue 16's flight-quality case: the Crazyflie 2.0 on a 1 m circle at
# 0.2 Hz (1.26 m/s, 1.58 m/s^2 centripetal) with its rotor drag on
# (c_rd = 1.025e-6, a linear drag of 0.34 /s), shipped controllers and
# sensing (motion capture 200 Hz, 10 ms; uplink 5 ms). scripts/bench's
# flight_quality section flies it; circle_drag_wind.yaml adds the seed's
# (5, 5, 5) m/s wind from the start, takeoff included.
scenario:
  vehicle: vehicles/crazyflie2.yaml
  controllers: controllers/crazyflie2.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0
  max_duration_s: 60
  initial_position: [1.0, 0.0, 0.0]
  aerodynamics: {rotor_drag: true}
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 2.0}
    - {action: trajectory, type: circle, center: [0.0, 0.0, 1.0], radius: 1.0, angular_rate: 1.2566370614359172,
       duration_s: 20.0, ramp_s: 2.0, yaw_deg: 0.0, hold_s: 1.0}
