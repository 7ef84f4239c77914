# The demo flight: take off to 1 m, visit three points, land.
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: goto, position: [1.0, 0.0, 1.0], yaw_deg: 0.0, hold_s: 1.0}
    - {action: goto, position: [1.0, 1.0, 1.2], yaw_deg: 45.0, hold_s: 1.0}
    - {action: goto, position: [0.0, 1.0, 0.8], yaw_deg: 90.0, hold_s: 1.0}
    - {action: land}
