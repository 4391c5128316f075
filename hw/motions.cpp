#include "hw/motions.h"

#include <algorithm>

#include "core/error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

namespace heft::hw {

namespace {

constexpr double kRad = M_PI / 180.0;

std::string formatted(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// The square's corners, split into `perSide` equal segments each: waypoints 0..4 * perSide.
std::vector<Eigen::Vector3d> subdividedSquare(const MotionCommand& square, int perSide) {
    std::vector<Eigen::Vector3d> out{square.waypoints_m.front()};
    for (size_t c = 1; c < square.waypoints_m.size(); ++c)
        for (int k = 1; k <= perSide; ++k) {
            double a = double(k) / perSide;
            out.push_back((1 - a) * square.waypoints_m[c - 1] + a * square.waypoints_m[c]);
        }
    return out;
}

}  // namespace

MotionCommand teachingMotion(const std::string& kind, const Eigen::Vector3d& centre, double side, double speed,
                             const TurnMotion& turn) {
    MotionCommand square = squarePath(centre, side, speed);
    if (kind == "square") return square;
    if (kind != "turn" && kind != "all-aspect")
        throw Error("unknown teaching motion '" + kind + "' (square, turn, all-aspect)");
    double perSideReal = 90.0 / turn.turnStep_deg;
    int perSide = int(std::lround(perSideReal));
    if (!(turn.turnStep_deg > 0) || perSide < 1 || std::abs(perSideReal - perSide) > 1e-9)
        throw Error("sim.turn_step_deg: the wrist's turn step must divide 90 degrees (" + formatted(turn.turnStep_deg) + " does not)");
    MotionCommand m = square;
    m.waypoints_m = subdividedSquare(square, perSide);
    // The wrist turns about the gripper's own vertical axis: yaw step by step, a full turn in all.
    for (size_t i = 0; i < m.waypoints_m.size(); ++i)
        m.orientations.emplace_back(Eigen::AngleAxisd(double(i) * turn.turnStep_deg * kRad, Eigen::Vector3d::UnitZ()));
    if (kind == "turn") return m;
    // The second square tilts about the world x axis (across the camera's view): up to +tilt (the
    // top towards the camera), back, down to -tilt (the bottom towards it), back.
    std::vector<Eigen::Vector3d> again = subdividedSquare(square, perSide);
    const int n = int(again.size()) - 1;
    for (int i = 1; i <= n; ++i) {
        double phase = 4.0 * i / n;  // 0..4: quarter by quarter
        double tilt = phase <= 1 ? phase : phase <= 3 ? 2 - phase : phase - 4;
        m.waypoints_m.push_back(again[size_t(i)]);
        m.orientations.emplace_back(Eigen::AngleAxisd(tilt * turn.tilt_deg * kRad, Eigen::Vector3d::UnitX()));
    }
    return m;
}

double pathLength(const MotionCommand& motion) {
    double length = 0;
    for (size_t i = 1; i < motion.waypoints_m.size(); ++i)
        length += (motion.waypoints_m[i] - motion.waypoints_m[i - 1]).norm();
    return length;
}

MotionCommand motionFrom(const MotionCommand& motion, double distance_m) {
    MotionCommand rest = motion;
    rest.waypoints_m.clear(), rest.orientations.clear();
    const auto& w = motion.waypoints_m;
    const bool turns = !motion.orientations.empty();
    if (w.empty()) return rest;
    double covered = 0;
    for (size_t i = 1; i < w.size(); ++i) {
        const double length = (w[i] - w[i - 1]).norm();
        if (covered + length <= distance_m || length == 0) {
            covered += length;
            continue;
        }
        const double a = std::max(0.0, distance_m - covered) / length;
        rest.waypoints_m.push_back(w[i - 1] + a * (w[i] - w[i - 1]));
        if (turns) rest.orientations.push_back(motion.orientations[i - 1].slerp(a, motion.orientations[i]).normalized());
        for (size_t k = i; k < w.size(); ++k) {
            rest.waypoints_m.push_back(w[k]);
            if (turns) rest.orientations.push_back(motion.orientations[k]);
        }
        return rest;
    }
    rest.waypoints_m.push_back(w.back());
    if (turns) rest.orientations.push_back(motion.orientations.back());
    return rest;
}

}  // namespace heft::hw
