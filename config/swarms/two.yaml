# Two AR.Drones, a and b, 1 m apart (launch/swarm.launch, docs/swarm.md).
# Per vehicle: type (config/vehicles/TYPE.yaml and config/controllers/TYPE.yaml,
# default ardrone), start [x, y, z] in metres, start_yaw_deg, and optionally a
# scenario (config/scenarios/FILE). The order gives each its LCM slot; the
# first publishes /clock. kestrel.Swarm.from_yaml reads the names from here too.
vehicles:
  a: {type: ardrone, start: [0.0, -0.5, 0.0]}
  b: {type: ardrone, start: [0.0, 0.5, 0.0]}
