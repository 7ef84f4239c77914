# The demo vehicle through a slow link: 50 ms of total latency, 25 ms from
# motion capture to the predictor and 25 ms of radio uplink, and the
# controllers' nominal model off the simulator's (mass +5 %, k_F -5 %), as
# in the latency benchmark. Flown over ROS by latency_test_node.
# Paths relative to tests/integration/.
scenario:
  vehicle: ../../config/vehicles/ardrone.yaml
  controllers: ../../config/controllers/ardrone.yaml
  links: ../../config/links.yaml
  duration_s: 600            # the test ends the flight
  truth: {mass: 1.05, thrust_coefficient: 0.95}
  position: {disturbance_compensation: true, disturbance_time_constant: 0.02}
  latency: {mocap_delay_s: 0.025, uplink_delay_s: 0.025}
