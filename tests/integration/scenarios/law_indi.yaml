# The default flight (ideal sensors, no wind, flown over ROS by the test)
# with the indi attitude law selected (achieved torque from the
# measured rotor speeds, which the attitude node reads on rotor_feedback). Paths relative to tests/integration/.
scenario:
  vehicle: ../../config/vehicles/ardrone.yaml
  controllers: ../../config/controllers/ardrone.yaml
  links: ../../config/links.yaml
  duration_s: 600            # the test ends the flight
  attitude_law: indi
