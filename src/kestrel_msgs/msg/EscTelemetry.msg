# Per-rotor ESC telemetry at a reduced rate (50 Hz), for plots and rviz.
Header header
string mode                 # open_loop | speed
bool armed
bool watchdog_tripped
float64[] thrust_setpoint   # [N]
float64[] speed_setpoint    # [rad/s]
float64[] speed             # measured [rad/s]
float64[] power             # measured electrical power [W]
float64[] command           # motor command (vehicle units, AR.Drone "n")
