# Hover at 1 m in a steady 3 m/s crosswind with gusts (rotor and body drag,
# axial inflow, Dryden turbulence) and the sensors' noise on: what the
# shipped controllers hold against a steady push. test_batch_runner flies it.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 30
  aerodynamics: {rotor_drag: true, body_drag: true, axial_inflow: true}
  wind:
    constant: [3.0, -1.5, 0.0]
    turbulence: {enabled: true, sigma: [0.3, 0.3, 0.15], length_scale: [67.0, 67.0, 10.0], airspeed: 3.0}
    seed: 21
  sensors:
    imu: {enabled: true, seed: 22}
    mocap: {position_noise_sigma: 0.0005, attitude_noise_sigma_deg: 0.1, seed: 23}
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: hold, hold_s: 60.0}
