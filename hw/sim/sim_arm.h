#pragma once
// A simulated arm: the gripper follows commanded paths at the commanded speed, turning the wrist
// smoothly along each segment when the command gives orientations, and reports its pose with a
// configurable lag and noise (on the position), as real arm kinematics do.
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

    // Test scenes: the gripper put at a pose at once (no motion, nothing running).
    void place(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
    // Moves the simulation clock; the gripper advances along the active path.
    void advanceTo(double t_s);
    const Eigen::Vector3d& truePosition() const { return position_; }
    const Eigen::Quaterniond& trueOrientation() const { return orientation_; }
    double time() const { return now_; }

private:
    ArmLimits limits_;
    struct Pose {
        double time_s;
        Eigen::Vector3d position;
        Eigen::Quaterniond orientation;
    };
    Eigen::Vector3d position_;
    Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
    std::vector<Eigen::Vector3d> path_;  // remaining waypoints
    std::vector<Eigen::Quaterniond> turns_;  // the orientation at each waypoint (empty: held)
    Eigen::Vector3d segmentStart_;        // where the active segment began, and how the wrist stood
    Eigen::Quaterniond segmentStartOrientation_ = Eigen::Quaterniond::Identity();
    size_t segment_ = 0;
    double speed_ = 0;
    double now_ = 0;
    double lag_, noise_;
    std::mt19937 rng_;
    std::deque<Pose> history_;
    ArmState reported_;
};

}  // namespace heft::hw::sim
