#pragma once
// The limits and timing of a real arm's driver, in the registry as driver.*. The driver checks
// every command against these before it sends it: safety does not depend on the GUI.
#include "core/params.h"
#include "hw/arm.h"

namespace heft::hw {

#define HEFT_DRIVER_PARAMS(X)                                                                                       \
    X(double, workspace_min_x_m, -0.5, inRange(-100, 100), "m", "Workspace box of the gripper, arm base frame: lowest x [bound: no arm reaches farther (kArmMaxReach_m)]")              \
    X(double, workspace_min_y_m, -0.5, inRange(-100, 100), "m", "Workspace box: lowest y [bound: as driver.workspace_min_x_m]")                                             \
    X(double, workspace_min_z_m, 0.05, inRange(-100, 100), "m", "Workspace box: lowest z (keeps the gripper off the table) [bound: as driver.workspace_min_x_m]")           \
    X(double, workspace_max_x_m, 0.5, inRange(-100, 100), "m", "Workspace box: highest x [bound: as driver.workspace_min_x_m]")                                             \
    X(double, workspace_max_y_m, 0.5, inRange(-100, 100), "m", "Workspace box: highest y [bound: as driver.workspace_min_x_m]")                                             \
    X(double, workspace_max_z_m, 0.8, inRange(-100, 100), "m", "Workspace box: highest z [bound: as driver.workspace_min_x_m]")                                             \
    X(double, max_speed_mps, 0.25, aboveUpTo(0, 10), "m/s", "Fastest gripper speed a command may ask for [bound: faster than any arm]")                          \
    X(double, max_acceleration_mps2, 0.5, aboveUpTo(0, 100), "m/s^2", "Largest gripper acceleration a command may ask for [bound: harder than any arm]")          \
    X(double, acceleration_mps2, 0.25, aboveUpTo(0, 100), "m/s^2", "Acceleration of the motions Heft commands [bound: harder than any arm]")                      \
    X(double, heartbeat_s, 0.1, inRange(0.001, 60), "s", "Heft tells the arm it is alive this often [bound: faster floods the link; slower is no heartbeat]")                                 \
    X(double, watchdog_s, 0.5, inRange(0.01, 600), "s", "No heartbeat (arm side) or no state (Heft side) for this long stops the arm [bound: an arm unwatched for ten minutes is not watched]") \
    X(double, connect_timeout_s, 2.0, inRange(0.01, 600), "s", "Giving up on connecting after this long [bound: a connection ten minutes away is none]")                             \
    X(double, latency_s, 0.0, inRange(0, 10), "s", "Latency of the arm's reported pose behind the camera's frames [bound: an arm later than this is not connected]")               \
    X(double, arrival_tolerance_m, 0.005, aboveUpTo(0, 100), "m", "A move that ends farther than this from its last waypoint failed [bound: as driver.workspace_min_x_m]") \
    X(double, move_time_factor, 2.0, inRange(1, 1000), "", "A move still running after this many times its planned time failed [bound: beyond, a stuck move is never noticed]")    \
    X(double, client_idle_s, 5.0, aboveUpTo(0, 86400), "s", "arm-server drops a client that has sent nothing for this long [bound: a day]")           \
    X(double, hello_idle_s, 1.0, aboveUpTo(0, 60), "s", "arm-server drops a connection that has sent nothing this long and no hello (client_idle_s if shorter) [bound: a minute; silent sockets must not hold the slots longer]") \
    X(double, hello_grace_s, 0.25, inRange(0, 60), "s", "arm-server: at its client limit a connection without a hello keeps its place this long before a newcomer may take it (the time a client has to say hello) [bound: as driver.hello_idle_s]") \
    X(int, max_clients, 8, inRange(1, 64), "", "arm-server: clients served at once (one controls, the others observe)")           \
    X(int, ur_heartbeat_register, 24, inRange(0, 47), "", "UR: output integer register the heartbeat counts in (24-47 are free)")

struct DriverParams {
    HEFT_DRIVER_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "driver.");
    void validate() const;  // throws heft::Error
    ArmLimits limits() const;
};

}  // namespace heft::hw
