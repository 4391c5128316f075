#include "hw/arm_drivers/driver_params.h"

#include "core/error.h"

namespace heft::hw {

void DriverParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_DRIVER_PARAMS(HEFT_PARAM_BIND)
}

void DriverParams::validate() const {
    if (!(workspace_min_x_m < workspace_max_x_m && workspace_min_y_m < workspace_max_y_m &&
          workspace_min_z_m < workspace_max_z_m))
        throw Error("driver.workspace_*: each minimum must be below its maximum");
    if (!(max_speed_mps > 0) || !(max_acceleration_mps2 > 0))
        throw Error("driver.max_speed_mps and driver.max_acceleration_mps2 must be positive");
    if (!(acceleration_mps2 > 0) || acceleration_mps2 > max_acceleration_mps2)
        throw Error("driver.acceleration_mps2 must be positive and at most driver.max_acceleration_mps2");
    if (!(heartbeat_s > 0) || !(watchdog_s > 2 * heartbeat_s))
        throw Error("driver.watchdog_s must be more than twice driver.heartbeat_s (both positive)");
    if (!(connect_timeout_s > 0)) throw Error("driver.connect_timeout_s must be positive");
    if (latency_s < 0) throw Error("driver.latency_s must not be negative");
    if (!(arrival_tolerance_m > 0)) throw Error("driver.arrival_tolerance_m must be positive");
    if (!(move_time_factor >= 1)) throw Error("driver.move_time_factor must be at least 1");
    if (!(client_idle_s > watchdog_s)) throw Error("driver.client_idle_s must be more than driver.watchdog_s");
    if (max_clients < 1 || max_clients > 64) throw Error("driver.max_clients must be 1 to 64");
    if (ur_heartbeat_register < 0 || ur_heartbeat_register > 47)
        throw Error("driver.ur_heartbeat_register must be an output integer register, 0-47");
}

ArmLimits DriverParams::limits() const {
    ArmLimits l;
    l.workspace_m = Eigen::AlignedBox3d(Eigen::Vector3d(workspace_min_x_m, workspace_min_y_m, workspace_min_z_m),
                                        Eigen::Vector3d(workspace_max_x_m, workspace_max_y_m, workspace_max_z_m));
    l.maxSpeed_mps = max_speed_mps;
    l.maxAcceleration_mps2 = max_acceleration_mps2;
    return l;
}

}  // namespace heft::hw
