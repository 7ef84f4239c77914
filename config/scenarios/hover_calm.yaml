# Take off to 1 m and hold there 5 s, no wind, ideal sensors: the calm
# takeoff-and-hover flight of scripts/bench's `realtime` key, flown in
# realtime and compared tick by tick with the lockstep run of this file.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0            # until the mission ends
  max_duration_s: 30
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: hold, hold_s: 5.0}
