# hover_calm.yaml in a light breeze: a steady 2 m/s wind with Dryden
# turbulence on top (rotor and body drag on, so the wind pushes), ideal
# sensors. The breezy takeoff-and-hover flight of scripts/bench's `realtime`
# key; the wind is seeded, so the lockstep run it is compared with meets the
# same gusts at the same ticks.
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 0            # until the mission ends
  max_duration_s: 30
  aerodynamics: {rotor_drag: true, body_drag: true}
  wind:
    constant: [2.0, 1.0, 0.0]
    turbulence: {enabled: true, sigma: [0.4, 0.4, 0.2], length_scale: [67.0, 67.0, 10.0], airspeed: 2.2}
    seed: 41
mission:
  start_delay_s: 0.5
  steps:
    - {action: takeoff, height: 1.0, hold_s: 1.0}
    - {action: hold, hold_s: 5.0}
