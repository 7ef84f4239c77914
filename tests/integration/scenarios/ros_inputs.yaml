# The default flight (ideal sensors, no wind), flown over ROS by
# ros_inputs_test_node, with a cmd_vel timeout of 2 s: lockstep runs 10-20x
# faster than real time, so the shipped 0.5 s is 25-50 ms of wall time, and a
# test process held up that long between two commands (a shared CI machine)
# would see velocity mode end mid-run. Paths relative to tests/integration/.
scenario:
  vehicle: ../../config/vehicles/ardrone.yaml
  controllers: ../../config/controllers/ardrone.yaml
  links: ../../config/links.yaml
  duration_s: 600            # the test ends the flight
  supervisor: {cmd_vel_timeout: 2.0}
