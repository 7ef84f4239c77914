# A minimum-snap flight through four waypoints (multicopter_tutorial) and a quintic
# point-to-point back (me425_hw2), then landing: the trajectory-tracking
# scenario of issue 6 (test_batch_runner asserts RMSE < 2 cm).
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0
  max_duration_s: 120
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 2.0}
    - {action: trajectory, type: minimum_snap, yaw_deg: 0.0, hold_s: 1.0,
       waypoints: [[0.0, 0.0, 1.0], [1.0, 0.0, 1.3], [1.0, 1.0, 1.0], [0.0, 1.0, 1.5], [0.0, 0.0, 1.0]],
       segment_times: [2.5, 2.5, 2.5, 2.5]}
    - {action: trajectory, type: quintic, from: [0.0, 0.0, 1.0], to: [1.5, -0.5, 1.2], duration_s: 3.0, hold_s: 1.0}
    - {action: land}
