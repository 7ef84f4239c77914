# The issue-19 study: the figure-eight flown with the motion-capture latency from
# 0 to 100 ms and the true mass from 20 % below to 20 % above what the
# controllers and the predictor assume, five turbulence seeds each, in a light
# turbulent breeze: 11 x 11 x 5 = 605 flights of 20 s.
#   scripts/sweep config/sweeps/latency_mass.yaml --out out/latency_mass
sweep:
  scenario: scenarios/figure_eight.yaml     # relative to config/
  design: grid
  overrides:
    scenario.duration_s: 20.0
    scenario.truth.thrust_coefficient: 1.0
    scenario.wind: {constant: [0.3, 0.0, 0.0], turbulence: {enabled: true, sigma: [0.2, 0.2, 0.1], length_scale: [67.0, 67.0, 10.0], airspeed: 2.0}}
  axes:
    scenario.latency.mocap_delay_s: [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1]
    scenario.truth.mass: [0.8, 0.84, 0.88, 0.92, 0.96, 1.0, 1.04, 1.08, 1.12, 1.16, 1.2]
    scenario.wind.seed: [1, 2, 3, 4, 5]
  metrics: [trajectory.rmse_m, position_rmse_m, position_max_error_m, mission]
  heatmap: {x: scenario.latency.mocap_delay_s, y: scenario.truth.mass, value: trajectory.rmse_m}
  diverged_above_m: 2.0
