# Station keeping in 3 m/s turbulence: Dryden gusts of 3 m/s standard
# deviation horizontally and 1 m/s vertically (the low-altitude Dryden
# model has sigma_w well below sigma_u near the ground; 1.5 m/s drove the
# vehicle into the ground from 1 m), hovering at 2 m, no mean wind,
# with the aerodynamics that make
# the air push (rotor drag, body drag, axial inflow, as helix_wind.yaml) and
# ideal sensors. The gust-rejection row of the INDI comparison
# (docs/attitude.md#indi): kestrel_batch reports the peak error per axis
# (trajectory.max_error_axis_m) over the flight; the takeoff is timed (it
# does not wait for the arrival tolerance, which the gusts may never allow). Seeded: every law meets
# the same gusts at the same ticks.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0            # until the mission ends
  max_duration_s: 60
  position: {max_tilt_deg: 60.0, max_horizontal_accel: 17.0}
  aerodynamics: {rotor_drag: true, body_drag: true, axial_inflow: true}
  wind:
    turbulence: {enabled: true, sigma: [3.0, 3.0, 1.0], length_scale: [67.0, 67.0, 10.0], airspeed: 3.0}
    seed: 43
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 2.0, hold_s: 4.0, wait: false}
    - {action: hold, hold_s: 30.0}
