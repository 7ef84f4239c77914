<!-- The five nodes of the flight stack, wired over LCM (config/links.yaml).
     mode: lockstep (the simulator is the clock, deterministic, faster than
     real time) or realtime (simulator on the wall clock at 1 kHz). -->
<launch>
  <arg name="mode" default="lockstep"/>
  <arg name="vehicle" default="ardrone"/>
  <arg name="config_dir" default="$(dirname)/../config"/>
  <arg name="vehicle_file" default="$(arg config_dir)/vehicles/$(arg vehicle).yaml"/>
  <arg name="controllers_file" default="$(arg config_dir)/controllers/$(arg vehicle).yaml"/>
  <arg name="links_file" default="$(arg config_dir)/links.yaml"/>
  <!-- A config/scenarios/*.yaml: vehicle, controllers, links, wind, sensor
       noise, truth perturbation and (optionally) a mission. Empty: the three
       files above with defaults, and no mission (fly it over ROS). -->
  <arg name="scenario" default=""/>
  <arg name="result_file" default=""/>
  <arg name="exit_when_mission_ends" default="false"/>
  <arg name="sim_log" default=""/>
  <arg name="duration" default="0"/>
  <arg name="rviz" default="false"/>
  <!-- A folder: every node writes its loop timing there at exit, <node>.json (docs/realtime.md). -->
  <arg name="timing_dir" default=""/>
  <!-- Sim time [s] from which each node's loop counts its heap allocations
       (reported as `allocations` in the timing file); negative: never. -->
  <arg name="count_allocations_from_s" default="-1"/>
  <!-- A config/realtime*.yaml: each node's scheduling (SCHED_FIFO and its
       priority, memory lock, CPUs, timer slack; docs/realtime.md). Empty:
       plain scheduling, nothing applied. -->
  <arg name="realtime_file" default=""/>
  <!-- Whether the loss of the ESC, attitude controller, predictor or
       position controller ends the launch (true), or the others fly on with
       their failsafes (false: fault experiments, docs/safety.md). The
       simulator is always required. -->
  <arg name="nodes_required" default="true"/>
  <!-- Whether roslaunch restarts the ESC, attitude controller, predictor and
       position controller when they die (needs nodes_required:=false: a
       required node cannot respawn). A restarted node joins the chain at the
       tick in flight; the position controller takes a flight in progress
       over, holding where the vehicle is (docs/safety.md). -->
  <arg name="respawn" default="false"/>
  <!-- The nodes refuse to start where an interface other than loopback is up
       (ROS 1 has no authentication: docs/safety.md, "The network"); true serves
       ROS on those interfaces too, for a network you trust. scripts/launch runs
       roslaunch in a loopback-only namespace instead. -->
  <!-- Failure injection (docs/safety.md, "Link loss"): LINK[@NODE]:FROM_S:DURATION_S[,...]. -->
  <arg name="inject_link_loss" default=""/>
  <arg name="allow_network" default="$(optenv KESTREL_ALLOW_NETWORK false)"/>
  <env name="KESTREL_ALLOW_NETWORK" value="$(arg allow_network)"/>

  <param name="/use_sim_time" value="true"/>
  <param name="/kestrel/mode" value="$(arg mode)"/>
  <param name="/kestrel/vehicle_file" value="$(arg vehicle_file)"/>
  <param name="/kestrel/controllers_file" value="$(arg controllers_file)"/>
  <param name="/kestrel/links_file" value="$(arg links_file)"/>
  <param name="/kestrel/scenario_file" value="$(arg scenario)"/>
  <param name="/kestrel/timing_dir" value="$(arg timing_dir)"/>
  <param name="/kestrel/count_allocations_from_s" value="$(arg count_allocations_from_s)" type="double"/>
  <param name="/kestrel/realtime_file" value="$(arg realtime_file)"/>
  <param name="/kestrel/inject_link_loss" value="$(arg inject_link_loss)" type="str"/>

  <group ns="$(arg vehicle)">
    <node pkg="kestrel_nodes" type="simulator_node" name="simulator" output="screen" required="true">
      <param name="log_file" value="$(arg sim_log)"/>
      <param name="duration" value="$(arg duration)"/>
    </node>
    <node pkg="kestrel_nodes" type="esc_node" name="esc" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)"/>
    <node pkg="kestrel_nodes" type="attitude_node" name="attitude_controller" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)"/>
    <node pkg="kestrel_nodes" type="predictor_node" name="predictor" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)"/>
    <node pkg="kestrel_nodes" type="position_node" name="position_controller" output="screen" required="$(arg nodes_required)" respawn="$(arg respawn)">
      <param name="result_file" value="$(arg result_file)"/>
      <param name="exit_when_mission_ends" value="$(arg exit_when_mission_ends)"/>
    </node>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/demo.rviz"/>
</launch>
