# circle_drag.yaml in a steady (5, 5, 5) m/s wind from the start: the
# takeoff must complete and the circle be held (the disturbance observer
# carries the wind's drag; the crazyflie2 controllers ship with it on).
scenario:
  vehicle: vehicles/crazyflie2.yaml
  controllers: controllers/crazyflie2.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0
  max_duration_s: 60
  initial_position: [1.0, 0.0, 0.0]
  aerodynamics: {rotor_drag: true}
  wind:
    constant: [5.0, 5.0, 5.0]
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 2.0}
    - {action: trajectory, type: circle, center: [0.0, 0.0, 1.0], radius: 1.0, angular_rate: 1.2566370614359172,
       duration_s: 20.0, ramp_s: 2.0, yaw_deg: 0.0, hold_s: 1.0}
