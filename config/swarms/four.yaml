# Four AR.Drones on the corners of a 1 m square (launch/swarm.launch,
# docs/swarm.md; the keys as in two.yaml).
vehicles:
  a: {type: ardrone, start: [-0.5, -0.5, 0.0]}
  b: {type: ardrone, start: [0.5, -0.5, 0.0]}
  c: {type: ardrone, start: [0.5, 0.5, 0.0]}
  d: {type: ardrone, start: [-0.5, 0.5, 0.0]}
