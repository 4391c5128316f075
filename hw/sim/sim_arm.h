#pragma once
// A simulated arm: the gripper follows commanded paths at the commanded speed (translation only),
// and reports its pose with a configurable lag and noise, as real arm kinematics do.
#include "hw/arm.h"

#include <deque>
#include <random>

namespace heft::hw::sim {

class SimArm : public Arm {
public:
    SimArm(ArmLimits limits, Eigen::Vector3d home, double lag_s, double noise_m, unsigned seed);
    std::string name() const override { return "simulated arm"; }
    ArmState state() const override { return reported_; }
    const ArmLimits& limits() const override { return limits_; }
    void execute(const MotionCommand& command) override;
    void stop() override;
    bool busy() const override { return segment_ < path_.size(); }

    // Moves the simulation clock; the gripper advances along the active path.
    void advanceTo(double t_s);
    const Eigen::Vector3d& truePosition() const { return position_; }
    double time() const { return now_; }

private:
    ArmLimits limits_;
    Eigen::Vector3d position_;
    std::vector<Eigen::Vector3d> path_;  // remaining waypoints
    size_t segment_ = 0;
    double speed_ = 0;
    double now_ = 0;
    double lag_, noise_;
    std::mt19937 rng_;
    std::deque<std::pair<double, Eigen::Vector3d>> history_;
    ArmState reported_;
};

}  // namespace heft::hw::sim
