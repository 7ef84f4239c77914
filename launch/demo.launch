<!-- The demo flight: take off to 1 m, visit three points, land
     (config/scenarios/demo.yaml), in real time, with rviz. The launch ends
     when the mission ends; result_file then says "completed" or why not. -->
<launch>
  <arg name="mode" default="realtime" doc="realtime (1 kHz on the wall clock, as a vehicle flies) or lockstep (deterministic)"/>
  <arg name="rviz" default="true" doc="whether rviz shows the flight (scripts/demo captures it when there is no display)"/>
  <arg name="scenario" default="$(dirname)/../config/scenarios/demo.yaml" doc="the mission and everything it flies with (config/scenarios/*.yaml)"/>
  <arg name="result_file" default="/tmp/kestrel_demo_result.txt" doc="where the position controller writes the mission result (completed, or why not)"/>
  <arg name="sim_log" default="" doc="a CSV file: the simulator's log of every tick"/>
  <arg name="record" default="" doc="a folder: the run recorded there, lcm.log, ros.bag, sim.csv (chain.launch; scripts/record adds manifest.json)"/>
  <arg name="duration" default="0" doc="sim time [s] after which the simulator stops and the launch ends (0: run until stopped)"/>
  <arg name="timing_dir" default="" doc="a folder: every node writes its loop timing there at exit (docs/realtime.md)"/>
  <arg name="realtime_file" default="" doc="a config/realtime*.yaml: each node's scheduling (empty: plain scheduling)"/>
  <!-- true: the position controller ends the launch when the mission ends
       (roslaunch then reports the required node's exit in red); scripts/demo
       leaves it false and ends roslaunch with a SIGINT once the result is
       written, as Ctrl-C does. -->
  <arg name="exit_when_mission_ends" default="false" doc="whether the position controller ends the launch when the mission ends (scripts/demo leaves it false and stops roslaunch itself)"/>
  <arg name="allow_network" default="$(optenv KESTREL_ALLOW_NETWORK false)" doc="as chain.launch: false refuses to start where an interface other than loopback is up"/>
  <include file="$(dirname)/chain.launch">
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="result_file" value="$(arg result_file)"/>
    <arg name="exit_when_mission_ends" value="$(arg exit_when_mission_ends)"/>
    <arg name="sim_log" value="$(arg sim_log)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="timing_dir" value="$(arg timing_dir)"/>
    <arg name="realtime_file" value="$(arg realtime_file)"/>
    <arg name="allow_network" value="$(arg allow_network)"/>
  </include>
</launch>
