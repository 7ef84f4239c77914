<!-- Several vehicles from one fleet file (config/swarms/*.yaml, docs/swarm.md):
     one chain.launch per vehicle in its namespace, each on its own LCM ports,
     one /clock, one time in lockstep, rviz with every vehicle. Started by
     kestrel_swarm (src/kestrel_py/scripts), which validates the file and
     launches the chains; scripts/swarm does the same from a shell. -->
<launch>
  <arg name="fleet" default="$(dirname)/../config/swarms/two.yaml" doc="a fleet file: vehicles: {NAME: {type: TYPE, start: [x, y, z]}, ...}"/>
  <arg name="mode" default="lockstep" doc="lockstep (the simulators keep one time, deterministic) or realtime (1 kHz on the wall clock)"/>
  <arg name="rviz" default="false" doc="whether rviz is started with every vehicle's displays"/>
  <arg name="timing_dir" default="" doc="a folder: each chain writes its loop timing to DIR/NAME/"/>
  <arg name="allow_network" default="$(optenv KESTREL_ALLOW_NETWORK false)" doc="as chain.launch's allow_network"/>
  <node pkg="kestrel_py" type="kestrel_swarm" name="swarm" output="screen" required="true"
        args="$(arg fleet) --mode $(arg mode) --rviz=$(arg rviz) --timing-dir=$(arg timing_dir) --arg allow_network:=$(arg allow_network)"/>
</launch>
