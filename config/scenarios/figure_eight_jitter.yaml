# figure_eight.yaml through a slow, jittery link: 50 ms of total latency on
# average, motion capture 20-30 ms late and the uplink 20-30 ms
# (uniform jitter, seeded, in sim time). Motion-capture samples come 5 ms
# apart, so with 10 ms of jitter some arrive after a newer one: the predictor
# slots them in at their time stamps; the vehicle discards commands that a
# newer one overtook. test_batch_runner and
# tests/integration/jitter_lockstep.sh fly it.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0
  max_duration_s: 90
  truth: {mass: 1.05, thrust_coefficient: 0.95}
  latency: {mocap_delay_s: 0.020, mocap_delay_jitter_s: 0.010, uplink_delay_s: 0.020, uplink_delay_jitter_s: 0.010,
            jitter_seed: 5}
  # The disturbance observer cancels what the model gets wrong (the 10 %
  # thrust deficit), so what is left of the tracking error is latency's.
  position: {disturbance_compensation: true, disturbance_time_constant: 0.02}
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 3.0, wait: false}
    - {action: trajectory, type: figure_eight, center: [0.0, 0.0, 1.0], amplitude: 1.0, angular_rate: 0.6,
       duration_s: 32.0, ramp_s: 2.0, yaw_deg: 0.0, hold_s: 1.0}
