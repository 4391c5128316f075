#pragma once
// The limits and timing of a real arm's driver, in the registry as driver.*. The driver checks
// every command against these before it sends it: safety does not depend on the GUI.
#include "core/params.h"
#include "hw/arm.h"

namespace heft::hw {

#define HEFT_DRIVER_PARAMS(X)                                                                                       \
    X(double, workspace_min_x_m, -0.5, noLimit(), "m", "Workspace box of the gripper, arm base frame: lowest x")              \
    X(double, workspace_min_y_m, -0.5, noLimit(), "m", "Workspace box: lowest y")                                             \
    X(double, workspace_min_z_m, 0.05, noLimit(), "m", "Workspace box: lowest z (keeps the gripper off the table)")           \
    X(double, workspace_max_x_m, 0.5, noLimit(), "m", "Workspace box: highest x")                                             \
    X(double, workspace_max_y_m, 0.5, noLimit(), "m", "Workspace box: highest y")                                             \
    X(double, workspace_max_z_m, 0.8, noLimit(), "m", "Workspace box: highest z")                                             \
    X(double, max_speed_mps, 0.25, above(0), "m/s", "Fastest gripper speed a command may ask for")                          \
    X(double, max_acceleration_mps2, 0.5, above(0), "m/s^2", "Largest gripper acceleration a command may ask for")          \
    X(double, acceleration_mps2, 0.25, above(0), "m/s^2", "Acceleration of the motions Heft commands")                      \
    X(double, heartbeat_s, 0.1, above(0), "s", "Heft tells the arm it is alive this often")                                 \
    X(double, watchdog_s, 0.5, above(0), "s", "No heartbeat (arm side) or no state (Heft side) for this long stops the arm") \
    X(double, connect_timeout_s, 2.0, above(0), "s", "Giving up on connecting after this long")                             \
    X(double, latency_s, 0.0, atLeast(0), "s", "Latency of the arm's reported pose behind the camera's frames")               \
    X(double, arrival_tolerance_m, 0.005, above(0), "m", "A move that ends farther than this from its last waypoint failed") \
    X(double, move_time_factor, 2.0, atLeast(1), "", "A move still running after this many times its planned time failed")    \
    X(double, client_idle_s, 5.0, above(0), "s", "arm-server drops a client that has sent nothing for this long")           \
    X(int, max_clients, 8, inRange(1, 64), "", "arm-server: clients served at once (one controls, the others observe)")           \
    X(int, ur_heartbeat_register, 24, inRange(0, 47), "", "UR: output integer register the heartbeat counts in (24-47 are free)")

struct DriverParams {
    HEFT_DRIVER_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "driver.");
    void validate() const;  // throws heft::Error
    ArmLimits limits() const;
};

}  // namespace heft::hw
