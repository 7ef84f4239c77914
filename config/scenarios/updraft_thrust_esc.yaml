# Hover at 1 m; a 2 m/s updraft switches on at t = 8 s. Electromechanical
# motors, blade-element/momentum rotors (axial inflow), noisy rotor
# feedback; the ESC calibrated by the static thrust test, thrust mode. The
# pair with updraft_speed_esc.yaml (speed mode, otherwise identical) is
# multicopter_tutorial's "height comparison in updraft" (tests/integration/updraft_esc.sh).
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0
  max_duration_s: 60
  motor_type: electromechanical
  aerodynamics: {axial_inflow: true}
  esc_mode: thrust
  esc_calibration: static_thrust_test
  # The ESC comparison: the position loop's disturbance observer would take
  # the updraft out above the ESC (both modes alike), so it is off here.
  position: {disturbance_compensation: false}
  wind:
    step: [0.0, 0.0, 2.0]
    step_time_s: 8.0
  sensors:
    rotor_feedback: {enabled: true}
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: hold, hold_s: 14.0}
