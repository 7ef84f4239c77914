# The demo flight: take off to 1 m, visit three points, land.
# Paths are relative to config/. Ideal sensors, no wind: see
# full_stack.yaml for a run with every model on.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0            # until the mission ends
  max_duration_s: 120
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: goto, position: [1.0, 0.0, 1.0], yaw_deg: 0.0, hold_s: 1.0}
    - {action: goto, position: [1.0, 1.0, 1.2], yaw_deg: 45.0, hold_s: 1.0}
    - {action: goto, position: [0.0, 1.0, 0.8], yaw_deg: 90.0, hold_s: 1.0}
    - {action: land}
