#include "hw/arm_drivers/driver_params.h"

#include "core/error.h"

namespace heft::hw {

void DriverParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_DRIVER_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void DriverParams::validate() const {
    const std::string prefix = "driver.";
    HEFT_DRIVER_PARAMS(HEFT_PARAM_CHECK)
    if (!(workspace_min_x_m < workspace_max_x_m && workspace_min_y_m < workspace_max_y_m &&
          workspace_min_z_m < workspace_max_z_m))
        throw Error("driver.workspace_*: each minimum must be below its maximum");
    if (acceleration_mps2 > max_acceleration_mps2)
        throw Error("driver.acceleration_mps2 must be at most driver.max_acceleration_mps2");
    if (!(watchdog_s > 2 * heartbeat_s)) throw Error("driver.watchdog_s must be more than twice driver.heartbeat_s");
    if (!(client_idle_s > watchdog_s)) throw Error("driver.client_idle_s must be more than driver.watchdog_s");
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
