#include "hw/sim/sim_arm.h"

#include "core/error.h"

#include <algorithm>

namespace heft::hw::sim {

SimArm::SimArm(ArmLimits limits, Eigen::Vector3d home, double lag, double noise, unsigned seed)
    : limits_(limits), position_(home), lag_(lag), noise_(noise), rng_(seed) {
    history_.push_back({0.0, home, orientation_});
    advanceTo(0.0);
}

void SimArm::execute(const MotionCommand& command) {
    std::string problem = checkMotion(command, limits_);
    if (!problem.empty()) throw Error("arm refused the motion: " + problem);
    path_ = command.waypoints_m;
    turns_ = command.orientations;
    segment_ = 0;
    speed_ = command.speed_mps;
    segmentStart_ = position_, segmentStartOrientation_ = orientation_;
}

void SimArm::stop() {
    path_.clear();
    turns_.clear();
    segment_ = 0;
}

void SimArm::place(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
    stop();
    position_ = position, orientation_ = orientation.normalized();
    history_.clear();
    history_.push_back({now_, position_, orientation_});
    advanceTo(now_);
}

void SimArm::advanceTo(double t) {
    double dt = std::max(0.0, t - now_);
    now_ = std::max(now_, t);
    double travel = speed_ * dt;
    // A waypoint reached with distance zero (the path's first, where the arm stands) takes its
    // orientation at once; the first segment of a turning motion starts where the arm stands.
    while (segment_ < path_.size() && (travel > 0 || (path_[segment_] - position_).norm() == 0)) {
        Eigen::Vector3d to = path_[segment_] - position_;
        double d = to.norm();
        if (d <= travel) {
            position_ = path_[segment_];
            if (!turns_.empty()) orientation_ = turns_[segment_];
            ++segment_;
            travel -= d;
            segmentStart_ = position_, segmentStartOrientation_ = orientation_;
        } else {
            position_ += to * (travel / d);
            travel = 0;
            // The wrist turns in proportion to the segment's distance covered.
            if (!turns_.empty()) {
                double length = (path_[segment_] - segmentStart_).norm();
                double a = length > 0 ? std::clamp((position_ - segmentStart_).norm() / length, 0.0, 1.0) : 1.0;
                orientation_ = segmentStartOrientation_.slerp(a, turns_[segment_]);
            }
        }
    }
    history_.push_back({now_, position_, orientation_});
    while (history_.size() > 2 && history_[1].time_s <= now_ - lag_ - 1.0) history_.pop_front();
    // Reported pose: the true one lag_ seconds ago (interpolated), plus noise on the position.
    double tr = now_ - lag_;
    Eigen::Vector3d p = history_.front().position;
    Eigen::Quaterniond q = history_.front().orientation;
    for (size_t i = 1; i < history_.size(); ++i) {
        if (history_[i].time_s >= tr) {
            const Pose& a0 = history_[i - 1];
            const Pose& a1 = history_[i];
            double a = a1.time_s > a0.time_s ? std::clamp((tr - a0.time_s) / (a1.time_s - a0.time_s), 0.0, 1.0) : 1.0;
            p = a0.position + a * (a1.position - a0.position);
            q = a0.orientation.slerp(a, a1.orientation);
            break;
        }
        p = history_[i].position;
        q = history_[i].orientation;
    }
    std::normal_distribution<double> n(0.0, noise_);
    if (noise_ > 0) p += Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
    reported_.time_s = now_;
    reported_.position_m = p;
    reported_.orientation = q.normalized();
    reported_.moving = busy();
}

}  // namespace heft::hw::sim
