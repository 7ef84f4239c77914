# State of the flight supervisor, published by the position controller.
Header header
string state                  # landed | armed | taking_off | flying | landing | emergency
bool armed
bool at_goal
geometry_msgs/Point goal      # current goal, world [m]
float64 goal_yaw              # [rad]
geometry_msgs/Point position  # predicted position, world [m]
geometry_msgs/Point reference # the position reference the controller tracks, for reference_time, world [m]
float64 reference_time        # the time that reference is for: now + uplink delay when the predictor compensates [s]
string mission                # idle | running | completed | failed (scripted mission, if any)
string message                # result of the last command
float64 trajectory_time       # [s] into the trajectory in progress, at reference_time (its start: reference_time - trajectory_time); -1: none
bool velocity_mode            # flying cmd_vel (ends supervisor.cmd_vel_timeout after the last command)
uint32 refused                # commands and inputs refused since start (every service, topic and action goal)
