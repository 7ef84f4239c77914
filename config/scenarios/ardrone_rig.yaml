# ardrone_backstepping's experiment on the constrained rig (its section 7, figures 12 and
# 15): the AR.Drone held at its centre of mass, translation locked, released
# from a 23-degree pitch disturbance. The seed's PID settles in about 2.7 s,
# its backstepping in about 2 s. Used by scripts/bench (key ardrone_rig,
# kestrel_rig_bench runs it once per attitude law).
scenario:
  vehicle: vehicles/ardrone.yaml
  controllers: controllers/ardrone.yaml
  links: links.yaml
  dt: 0.001
  duration_s: 10
  constrained_rig: true
  initial_position: [0.0, 0.0, 1.0]
  initial_pitch_deg: 23.0
  allocation: minimum_thrust     # ardrone_backstepping eq. 20-23: least total thrust, smallest rotor at its minimum
  esc_mode: open_loop            # the stock map, ardrone_backstepping eq. 24
  attitude_gains:                # the seed's own gains, tuned on this rig
    euler_pid: {kp: [0.1, 0.1, 0.09], ki: [0.06, 0.06, 0.05], kd: [0.05, 0.05, 0.05], integral_limit: [0.5, 0.5, 0.5]}  # table 2, experimental
    backstepping: {c_angle: [10.0, 10.0, 6.0], c_rate: [3.0, 3.0, 2.0]}   # table 3, experimental (k1 k3 k5 / k2 k4 k6)
