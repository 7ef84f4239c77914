# mishra2017's benchmark trajectory (its table 4.1). The seed does not give the
# helix's shape; issue 6 fixes it: radius 1 m, 0.5 rad/s, climb 0.1 m/s,
# 50 s, yaw 0, starting from hover on the helix (the vehicle takes off at
# the start point (1, 0, 1) and holds there). The helix starts from rest
# with a 2 s smooth ramp (periodic_trajectories.hpp): a hovering vehicle
# cannot take 0.51 m/s at once. No wind; helix_wind.yaml adds the
# seed's 5, 5, 5 m/s wind step at 25 s into the helix.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0
  max_duration_s: 120
  initial_position: [1.0, 0.0, 0.0]
  # This project's best law flies with the disturbance observer (the
  # predictor's model-error estimate cancelled, controllers file) and an
  # envelope for the seed's wind: holding station against 5, 5, 5 m/s takes
  # 47-57 degrees of tilt with this vehicle's drag (helix_wind.yaml).
  # The observer's estimate is extrapolated along its rate by the lag of the
  # chain behind it (disturbance_lead_s; 65 ms with the shipped attitude
  # loop, 20 ms with the faster one below): around the helix the drag changes
  # with the vehicle's velocity, and a lagging estimate left 2 cm of error.
  # The observer replaces the integral: both remove a steady error, and
  # together the integral winds up in the wind step and unwinds for 10 s.
  # The best law's attitude loop for the seed's wind (issue 16): re-tilting
  # by about 50 degrees is what the step's peak is made of, and quaternion_pd's
  # shipped 6 rad/s rate limit and 18 rad/s bandwidth set its pace. With 12
  # rad/s and 25 rad/s the peak fell from 12.3 / 9.7 / 11.8 cm to under 9 cm
  # per axis; the observer's lead then needs only the faster loop's lag
  # (20 ms) and its rate low-pass 0.15 s.
  attitude_gains: {quaternion_pd: {natural_frequency: [25.0, 25.0, 6.0], damping: [0.8, 0.8, 0.9], max_rate: [12.0, 12.0, 3.0]}}
  position: {max_tilt_deg: 60.0, max_horizontal_accel: 17.0, disturbance_compensation: true, disturbance_time_constant: 0.02,
             disturbance_rate_time_constant: 0.15, disturbance_lead_s: 0.02, integral_gain: [0.0, 0.0, 0.0]}
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 3.0, wait: false}   # timed: a law with a steady offset (mass +20 %) still starts the helix
    - {action: trajectory, type: helix, center: [0.0, 0.0, 1.0], radius: 1.0, angular_rate: 0.5, climb_rate: 0.1,
       duration_s: 50.0, ramp_s: 2.0, yaw_deg: 0.0, hold_s: 1.0}
