# The LCM fast path. Each hot link has its own multicast port; ttl=0 keeps
# traffic on this host (on loopback: no iface option). Two hosts: the launch
# argument lcm_interface:=NAME puts every link on that interface with ttl=1
# (docs/two_hosts.md); no copy of this file is needed. A subscriber's queue is its socket's receive buffer,
# read by the node's loop thread (kestrel_nodes/udpm_socket.hpp):
# recv_buf_size (2 MB) holds about a second of 1 kHz messages while a process
# is descheduled on a busy machine (what overflows is counted, socket_drops).
# Every channel name is prefixed by the vehicle name.
# Latency is modelled here in simulation time, never left to scheduling.
links:
  imu:             {channel: imu,             url: "udpm://239.255.76.67:7611?ttl=0&recv_buf_size=2097152"}
  mocap:           {channel: mocap,           url: "udpm://239.255.76.67:7612?ttl=0&recv_buf_size=2097152"}
  rotor_feedback:  {channel: rotor_feedback,  url: "udpm://239.255.76.67:7613?ttl=0&recv_buf_size=2097152"}
  state_estimate:  {channel: state_estimate,  url: "udpm://239.255.76.67:7614?ttl=0&recv_buf_size=2097152"}
  attitude_setpoint: {channel: attitude_setpoint, url: "udpm://239.255.76.67:7615?ttl=0&recv_buf_size=2097152"}
  rotor_thrust_setpoint: {channel: rotor_thrust_setpoint, url: "udpm://239.255.76.67:7616?ttl=0&recv_buf_size=2097152"}
  motor_command:   {channel: motor_command,   url: "udpm://239.255.76.67:7617?ttl=0&recv_buf_size=2097152"}
latency:
  mocap_rate_hz: 200.0        # motion capture sample rate
  mocap_delay_s: 0.010        # motion capture -> predictor
  uplink_delay_s: 0.005       # position controller -> attitude controller (radio)
  # Jitter: each sample / command is late by a further whole number of ticks,
  # uniform in [0, jitter], from a seeded source (sim time: lockstep and
  # batch runs stay deterministic). Motion-capture samples then arrive out
  # of order when the jitter exceeds the 5 ms sample period (the predictor
  # slots them in by time stamp); an overtaken command is discarded by the
  # vehicle. The predictor acts for the mean uplink delay.
  telemetry_delay_s: 0.010    # onboard IMU -> predictor, when predictor.imu_telemetry is on
  mocap_delay_jitter_s: 0.0
  uplink_delay_jitter_s: 0.0
  jitter_seed: 29
