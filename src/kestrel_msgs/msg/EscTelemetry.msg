# Per-rotor ESC telemetry at a reduced rate (50 Hz), for plots and rviz.
Header header
string mode                 # open_loop | speed | thrust
bool armed
bool watchdog_tripped
float64[] thrust_setpoint   # [N]
float64[] speed_setpoint    # [rad/s]
float64[] thrust_estimate   # [N]: thrust mode's estimate from speed and power; speed mode k_F w^2; open loop the setpoint
float64[] axial_velocity_estimate  # [m/s]: thrust mode's estimate of the rotor's axial speed through the air (< 0: updraft)
float64[] speed             # measured [rad/s]
float64[] power             # measured electrical power [W]
float64[] command           # motor command (vehicle units, AR.Drone "n")
