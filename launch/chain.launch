<!-- The five nodes of the flight stack of one vehicle, wired over LCM
     (config/links.yaml), in the namespace /NAME. mode: lockstep (the
     simulator is the clock, deterministic, faster than real time) or
     realtime (simulator on the wall clock at 1 kHz). Several vehicles:
     launch/swarm.launch (docs/swarm.md). Two hosts, the onboard half
     (simulator, ESC, attitude controller) on one, the offboard half (the
     ROS master, predictor, position controller, rviz) on the other:
     part:=onboard / part:=offboard with lcm_interface:=NAME and
     allow_network:=true (docs/two_hosts.md). roslaunch's ros-args option
     lists the arguments with their doc. -->
<launch>
  <arg name="mode" default="lockstep" doc="lockstep (the simulator is the clock, deterministic) or realtime (1 kHz on the wall clock)"/>
  <arg name="vehicle" default="ardrone" doc="the vehicle type: config/vehicles/TYPE.yaml and config/controllers/TYPE.yaml (a scenario names its own)"/>
  <arg name="name" default="$(arg vehicle)" doc="the vehicle's name: its ROS namespace, tf prefix and LCM channel prefix (a letter, then letters, digits, _)"/>
  <arg name="slot" default="0" doc="which block of LCM ports the chain takes (every port of the links file + slot x its span): two chains on one host need different slots"/>
  <arg name="start_position" default="" doc="the start [x, y, z] in metres (empty: the scenario's)"/>
  <arg name="start_yaw_deg" default="" doc="the start yaw in degrees (empty: the scenario's)"/>
  <arg name="publish_clock" default="true" doc="whether this chain's simulator publishes /clock (exactly one chain of a fleet does)"/>
  <arg name="peers" default="" doc="the other vehicles' names, comma-separated: in lockstep no simulator runs ahead of a peer by more than ~max_lead_s, and the supervisor keeps go-to targets apart"/>
  <arg name="config_dir" default="$(dirname)/../config" doc="where the vehicle, controllers and links files are looked up"/>
  <arg name="vehicle_file" default="$(arg config_dir)/vehicles/$(arg vehicle).yaml" doc="the vehicle's physics (used when scenario is empty)"/>
  <arg name="controllers_file" default="$(arg config_dir)/controllers/$(arg vehicle).yaml" doc="the controllers' gains (used when scenario is empty)"/>
  <arg name="links_file" default="$(arg config_dir)/links.yaml" doc="the LCM links and their latencies (used when scenario is empty)"/>
  <arg name="scenario" default="" doc="a config/scenarios/*.yaml: vehicle, controllers, links, wind, sensors, truth perturbation, mission; empty: the three files above, no mission (fly it over ROS)"/>
  <arg name="result_file" default="" doc="where the position controller writes the mission's result (completed, or why not)"/>
  <arg name="exit_when_mission_ends" default="false" doc="whether the position controller (a required node) ends the launch when the mission ends"/>
  <arg name="sim_log" default="" doc="a CSV file: the simulator's log of every tick (truth, commands, wind)"/>
  <arg name="record" default="" doc="a folder: the run recorded there (docs/recording.md): lcm.log (every LCM link, lcm_recorder), recorder.json, ros.bag (rosbag record -a) and sim.csv (the simulator's log, unless sim_log names a file); empty: no recording"/>
  <arg name="duration" default="0" doc="sim time [s] after which the simulator stops (0: the scenario's, or run until stopped)"/>
  <arg name="rviz" default="false" doc="whether rviz is started with a view of this vehicle"/>
  <arg name="timing_dir" default="" doc="a folder: every node writes its loop timing there at exit, NODE.json (docs/realtime.md)"/>
  <arg name="count_allocations_from_s" default="-1" doc="sim time [s] from which each loop counts its heap allocations (negative: never)"/>
  <arg name="realtime_file" default="" doc="a config/realtime*.yaml: each node's scheduling (SCHED_FIFO, priority, memory lock, CPUs; empty: plain scheduling)"/>
  <arg name="nodes_required" default="true" doc="whether the loss of the ESC, attitude controller, predictor or position controller ends the launch (false: the others fly on with their failsafes; the simulator is always required)"/>
  <arg name="respawn" default="false" doc="whether roslaunch restarts the ESC, controllers and predictor when they die (needs nodes_required:=false; docs/safety.md)"/>
  <arg name="inject_link_loss" default="" doc="failure injection, LINK[@NODE]:FROM_S:DURATION_S[,...] (docs/safety.md, Link loss)"/>
  <arg name="allow_network" default="$(optenv KESTREL_ALLOW_NETWORK false)" doc="false: the nodes refuse to start where an interface other than loopback is up (ROS 1 has no authentication; docs/safety.md); true: serve ROS there too, for a network you trust"/>
  <arg name="part" default="all" doc="which nodes this launch starts: all (the five), onboard (simulator, esc, attitude_controller) or offboard (predictor, position_controller, rviz): two hosts, docs/two_hosts.md"/>
  <arg name="bridge" default="false" doc="whether the bridge node republishes the fast LCM links as standard ROS messages (imu, rotor_speeds/measured, motor_commands, wrench_setpoint; docs/bridge.md)"/>
  <arg name="bridge_decimation" default="10" doc="the bridge republishes one message in this many ticks, 1..1000 (10: 100 Hz of sim time)"/>
  <arg name="lcm_interface" default="" doc="the network interface every LCM link is sent and joined on, with ttl 1 (two hosts: the interface to the other one; needs allow_network:=true); empty: each link as its links file says (loopback)"/>
  <!-- part must be one of the three: anything else stops the launch here, naming the arg -->
  <arg name="_part_checked" value="$(eval part if part in ('all', 'onboard', 'offboard') else arg('part_must_be_all_onboard_or_offboard'))"/>
  <arg name="_onboard" value="$(eval part in ('all', 'onboard'))"/>
  <arg name="_offboard" value="$(eval part in ('all', 'offboard'))"/>
  <env name="KESTREL_ALLOW_NETWORK" value="$(arg allow_network)"/>

  <param name="/use_sim_time" value="true"/>

  <!-- The chain's parameters live in the vehicle's namespace (kestrel/...,
       resolved by each node in its own namespace): several chains side by
       side never read each other's (docs/swarm.md). -->
  <group ns="$(arg name)">
    <param name="kestrel/mode" value="$(arg mode)"/>
    <param name="kestrel/name" value="$(arg name)"/>
    <param name="kestrel/slot" value="$(arg slot)" type="int"/>
    <rosparam if="$(eval start_position != '')" param="kestrel/start_position" subst_value="true">$(arg start_position)</rosparam>
    <param if="$(eval start_yaw_deg != '')" name="kestrel/start_yaw_deg" value="$(arg start_yaw_deg)" type="double"/>
    <param name="kestrel/vehicle_file" value="$(arg vehicle_file)"/>
    <param name="kestrel/controllers_file" value="$(arg controllers_file)"/>
    <param name="kestrel/links_file" value="$(arg links_file)"/>
    <param name="kestrel/scenario_file" value="$(arg scenario)"/>
    <param name="kestrel/timing_dir" value="$(arg timing_dir)"/>
    <param name="kestrel/count_allocations_from_s" value="$(arg count_allocations_from_s)" type="double"/>
    <param name="kestrel/realtime_file" value="$(arg realtime_file)"/>
    <param name="kestrel/inject_link_loss" value="$(arg inject_link_loss)" type="str"/>
    <!-- lcm_interface is each node's own (~lcm_interface), not kestrel/...: the
         interface is the host's, and the two hosts' launches share one master. -->
    <!-- Recording (record:=DIR): the fast links from the chain's own
         configuration (links file, name, slot, interface), the ROS side with
         rosbag. Neither is required: a recorder that fails leaves the flight
         alone. First in the group: roslaunch starts the nodes in this order, so
         the recorder is up early (a log's first tick: kestrel_lcm_to_csv's summary). -->
    <node if="$(eval record != '')" pkg="kestrel_record" type="lcm_recorder" name="lcm_recorder" output="screen">
      <param name="lcm_interface" value="$(arg lcm_interface)" type="str"/>
      <param name="log_file" value="$(arg record)/lcm.log"/>
      <param name="summary_file" value="$(arg record)/recorder.json"/>
    </node>
    <node if="$(eval record != '')" pkg="rosbag" type="record" name="rosbag_record" args="--all --output-name=$(arg record)/ros.bag"/>
    <node if="$(arg _onboard)" pkg="kestrel_nodes" type="simulator_node" name="simulator" output="screen" required="true">
      <param name="lcm_interface" value="$(arg lcm_interface)" type="str"/>
      <param name="log_file" value="$(eval sim_log if sim_log != '' or record == '' else record + '/sim.csv')"/>
      <param name="duration" value="$(arg duration)"/>
      <param name="publish_clock" value="$(arg publish_clock)"/>
      <rosparam param="peers" subst_value="true">[$(arg peers)]</rosparam>
    </node>
    <node if="$(arg _onboard)" pkg="kestrel_nodes" type="esc_node" name="esc" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)">
      <param name="lcm_interface" value="$(arg lcm_interface)" type="str"/>
    </node>
    <node if="$(arg _onboard)" pkg="kestrel_nodes" type="attitude_node" name="attitude_controller" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)">
      <param name="lcm_interface" value="$(arg lcm_interface)" type="str"/>
    </node>
    <node if="$(arg _offboard)" pkg="kestrel_nodes" type="predictor_node" name="predictor" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)">
      <param name="lcm_interface" value="$(arg lcm_interface)" type="str"/>
      <param name="simulator_on_this_host" value="$(eval part != 'offboard')" type="bool"/>
    </node>
    <node if="$(arg _offboard)" pkg="kestrel_nodes" type="position_node" name="position_controller" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)">
      <param name="lcm_interface" value="$(arg lcm_interface)" type="str"/>
      <param name="simulator_on_this_host" value="$(eval part != 'offboard')" type="bool"/>
      <param name="result_file" value="$(arg result_file)"/>
      <param name="exit_when_mission_ends" value="$(arg exit_when_mission_ends)"/>
      <rosparam param="peers" subst_value="true">[$(arg peers)]</rosparam>
    </node>
    <!-- Only listens on LCM: neither time mode waits for it. On the host of
         the onboard half when the chain is split (it reads the onboard links). -->
    <node if="$(eval bridge and _onboard)" pkg="kestrel_nodes" type="bridge_node" name="bridge" output="screen">
      <param name="lcm_interface" value="$(arg lcm_interface)" type="str"/>
      <param name="decimation" value="$(arg bridge_decimation)" type="int"/>
    </node>
  </group>

  <!-- rviz/demo.rviz is written for a vehicle named ardrone; for another
       name kestrel_rviz turns it into one for that name. -->
  <node if="$(eval rviz and _offboard and name == 'ardrone')" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/demo.rviz"/>
  <node if="$(eval rviz and _offboard and name != 'ardrone')" pkg="kestrel_py" type="kestrel_rviz" name="rviz" args="$(arg name)"/>
</launch>
