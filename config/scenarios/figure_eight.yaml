# A figure-eight (x = A sin(w s), y = A/2 sin(2 w s), A = 1 m, w = 0.6 rad/s,
# 30 s after a 2 s smooth start) at 1 m, the latency benchmark's flight
# (issue 7: kestrel_predictor_bench sweeps the link latency over it, with
# the simulator's mass 5 % above and thrust coefficient 5 % below what the
# controllers and the predictor assume).
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0
  max_duration_s: 90
  truth: {mass: 1.05, thrust_coefficient: 0.95}
  # The disturbance observer cancels what the model gets wrong (the 10 %
  # thrust deficit), so what is left of the tracking error is latency's.
  position: {disturbance_compensation: true, disturbance_time_constant: 0.02}
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 3.0, wait: false}
    - {action: trajectory, type: figure_eight, center: [0.0, 0.0, 1.0], amplitude: 1.0, angular_rate: 0.6,
       duration_s: 32.0, ramp_s: 2.0, yaw_deg: 0.0, hold_s: 1.0}
