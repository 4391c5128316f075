#include "hw/sim/sim_arm.h"

#include "core/error.h"

namespace heft::hw::sim {

SimArm::SimArm(ArmLimits limits, Eigen::Vector3d home, double lag, double noise, unsigned seed)
    : limits_(limits), position_(home), lag_(lag), noise_(noise), rng_(seed) {
    history_.emplace_back(0.0, home);
    advanceTo(0.0);
}

void SimArm::execute(const MotionCommand& command) {
    std::string problem = checkMotion(command, limits_);
    if (!problem.empty()) throw Error("arm refused the motion: " + problem);
    path_ = command.waypoints_m;
    segment_ = 0;
    speed_ = command.speed_mps;
}

void SimArm::stop() {
    path_.clear();
    segment_ = 0;
}

void SimArm::advanceTo(double t) {
    double dt = std::max(0.0, t - now_);
    now_ = std::max(now_, t);
    double travel = speed_ * dt;
    while (segment_ < path_.size() && travel > 0) {
        Eigen::Vector3d to = path_[segment_] - position_;
        double d = to.norm();
        if (d <= travel) {
            position_ = path_[segment_++];
            travel -= d;
        } else {
            position_ += to * (travel / d);
            travel = 0;
        }
    }
    history_.emplace_back(now_, position_);
    while (history_.size() > 2 && history_[1].first <= now_ - lag_ - 1.0) history_.pop_front();
    // Reported pose: the true one lag_ seconds ago (linear interpolation), plus noise.
    double tr = now_ - lag_;
    Eigen::Vector3d p = history_.front().second;
    for (size_t i = 1; i < history_.size(); ++i) {
        if (history_[i].first >= tr) {
            const auto& [t0, p0] = history_[i - 1];
            const auto& [t1, p1] = history_[i];
            double a = t1 > t0 ? std::clamp((tr - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
            p = p0 + a * (p1 - p0);
            break;
        }
        p = history_[i].second;
    }
    std::normal_distribution<double> n(0.0, noise_);
    if (noise_ > 0) p += Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
    reported_.time_s = now_;
    reported_.position_m = p;
    reported_.moving = busy();
}

}  // namespace heft::hw::sim
