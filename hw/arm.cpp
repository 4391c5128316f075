#include "hw/arm.h"

#include <cstdio>

namespace heft::hw {

std::string checkMotion(const MotionCommand& c, const ArmLimits& limits) {
    char buf[256];
    if (c.waypoints_m.empty()) return "motion command has no waypoints";
    if (!(c.speed_mps > 0)) {
        std::snprintf(buf, sizeof buf, "speed %.3f m/s must be positive", c.speed_mps);
        return buf;
    }
    if (c.speed_mps > limits.maxSpeed_mps) {
        std::snprintf(buf, sizeof buf, "speed %.3f m/s exceeds the arm's limit of %.3f m/s", c.speed_mps,
                      limits.maxSpeed_mps);
        return buf;
    }
    if (!(c.acceleration_mps2 > 0)) {
        std::snprintf(buf, sizeof buf, "acceleration %.3f m/s^2 must be positive", c.acceleration_mps2);
        return buf;
    }
    if (c.acceleration_mps2 > limits.maxAcceleration_mps2) {
        std::snprintf(buf, sizeof buf, "acceleration %.3f m/s^2 exceeds the arm's limit of %.3f m/s^2",
                      c.acceleration_mps2, limits.maxAcceleration_mps2);
        return buf;
    }
    for (size_t i = 0; i < c.waypoints_m.size(); ++i) {
        const auto& p = c.waypoints_m[i];
        if (!p.allFinite() || !limits.workspace_m.contains(p)) {
            std::snprintf(buf, sizeof buf, "waypoint %zu (%.3f, %.3f, %.3f) m lies outside the workspace", i, p.x(),
                          p.y(), p.z());
            return buf;
        }
    }
    return {};
}

MotionCommand squarePath(const Eigen::Vector3d& c, double side, double speed) {
    double h = side / 2;
    MotionCommand m;
    m.speed_mps = speed;
    m.waypoints_m = {c + Eigen::Vector3d(-h, 0, -h), c + Eigen::Vector3d(h, 0, -h), c + Eigen::Vector3d(h, 0, h),
                     c + Eigen::Vector3d(-h, 0, h), c + Eigen::Vector3d(-h, 0, -h)};
    return m;
}

}  // namespace heft::hw
