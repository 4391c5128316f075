#include "hw/arm.h"

#include "core/error.h"

#include <chrono>
#include <thread>

#include <algorithm>
#include <cmath>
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
    return checkTurns(c, limits);
}

std::string checkTurns(const MotionCommand& c, const ArmLimits& limits) {
    char buf[256];
    if (c.orientations.empty()) return {};
    if (c.orientations.size() != c.waypoints_m.size()) {
        std::snprintf(buf, sizeof buf, "the motion has %zu orientations for %zu waypoints", c.orientations.size(),
                      c.waypoints_m.size());
        return buf;
    }
    constexpr double kDeg = 180.0 / M_PI;
    for (size_t i = 0; i < c.orientations.size(); ++i) {
        const Eigen::Quaterniond& q = c.orientations[i];
        if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6) {
            std::snprintf(buf, sizeof buf, "orientation %zu is not a unit quaternion", i);
            return buf;
        }
        double tilt = std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)) * kDeg;
        if (tilt > limits.maxTilt_deg + 1e-9) {
            std::snprintf(buf, sizeof buf, "orientation %zu tilts the gripper %.1f deg from the vertical, beyond the arm's limit of %.1f deg",
                          i, tilt, limits.maxTilt_deg);
            return buf;
        }
        if (i == 0) continue;
        double turn = c.orientations[i - 1].angularDistance(q) * kDeg;
        double seconds = (c.waypoints_m[i] - c.waypoints_m[i - 1]).norm() / c.speed_mps;
        if (turn > 1e-9 && (seconds <= 0 || turn / seconds > limits.maxTurnRate_degps + 1e-9)) {
            std::snprintf(buf, sizeof buf, "segment %zu turns the gripper %.1f deg in %.2f s, faster than the arm's limit of %.1f deg/s",
                          i, turn, seconds, limits.maxTurnRate_degps);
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

void waitUntilStill(Arm& arm, double timeout_s, const std::string& what, const std::function<bool()>& stopRequested,
                    const std::function<void()>& whileMoving) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    // The arm's first report of the move may come a state period after the command.
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    while (arm.busy() || arm.state().moving) {
        if (stopRequested && stopRequested()) {
            arm.stop();
            throw Error(what + ": stopped");
        }
        if (!arm.connected()) throw Error(arm.name() + ": " + arm.fault());
        if (Clock::now() > deadline) {
            arm.stop();
            throw Error(arm.name() + " did not finish " + what + " in " + std::to_string(int(timeout_s)) + " s");
        }
        if (whileMoving) whileMoving();
        else std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!arm.fault().empty()) throw Error(arm.name() + ": " + arm.fault());
}

}  // namespace heft::hw
