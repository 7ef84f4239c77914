# Take off to 1 m and hold until the flight has lasted about 60 s of sim
# time, in hover_breezy.yaml's light breeze (steady 2.2 m/s with Dryden
# turbulence, rotor and body drag on), ideal sensors: scripts/bench's
# `realtime` timing run (loop jitter, IMU-to-motor latency, CPU of the chain
# under each scheduling) and, cut short, its two-CPU-hog run. The gusts keep
# every motor command changing from tick to tick (in calm air the hover
# settles until the command repeats for tens of ticks), so a tick that
# the realtime simulator flies on a held command shows in its log.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0            # until the mission ends
  max_duration_s: 90
  aerodynamics: {rotor_drag: true, body_drag: true}
  wind:
    constant: [2.0, 1.0, 0.0]
    turbulence: {enabled: true, sigma: [0.4, 0.4, 0.2], length_scale: [67.0, 67.0, 10.0], airspeed: 2.2}
    seed: 41
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: hold, hold_s: 56.0}
