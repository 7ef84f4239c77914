# A 60 s flight of the whole stack with every simulator model on: sensor
# noise and biases, motion-capture noise and delay, turbulent wind with a
# mean breeze, all four aerodynamic effects, electromechanical motors. Used by the simulator benchmark (real-time
# factor) and by the lockstep-vs-batch agreement test.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 60
  motor_type: electromechanical        # DC motors, voltage in (vehicle file's constants)
  aerodynamics: {rotor_drag: true, body_drag: true, ground_effect: true, axial_inflow: true}
  wind:
    constant: [0.5, 0.2, 0.0]
    turbulence: {enabled: true, sigma: [0.3, 0.3, 0.15], length_scale: [67.0, 67.0, 10.0], airspeed: 2.0}
    seed: 11
  sensors:
    imu: {enabled: true, seed: 12}
    mocap: {position_noise_sigma: 0.0005, attitude_noise_sigma_deg: 0.1, seed: 13}
    rotor_feedback: {enabled: true, speed_noise_sigma: 1.0, power_noise_sigma: 0.05, seed: 14}
mission:
  start_delay_s: 0.5
  steps:
    # A timed sequence (wait: false): the PD position law has no integral
    # action yet, so in wind it holds a few centimetres off the goal.
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: goto, position: [1.0, 0.0, 1.0], hold_s: 6.0, wait: false}
    - {action: goto, position: [1.0, 1.0, 1.5], yaw_deg: 90.0, hold_s: 6.0, wait: false}
    - {action: goto, position: [0.0, 1.0, 1.0], yaw_deg: 180.0, hold_s: 6.0, wait: false}
    - {action: goto, position: [0.0, 0.0, 1.0], yaw_deg: 0.0, hold_s: 6.0, wait: false}
    - {action: hold, hold_s: 60.0}
