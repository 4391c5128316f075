#pragma once
// An arm: reports timestamped gripper poses and executes motion commands (a path and a speed)
// inside hard workspace and speed limits. A command outside the limits is refused whole.
#include "core/frame.h"

#include <Eigen/Geometry>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace heft::hw {

struct ArmLimits {
    Eigen::AlignedBox3d workspace_m;  // gripper positions allowed, world frame
    double maxSpeed_mps = 0.25;
    double maxAcceleration_mps2 = 1.0;
    // Wrist limits of a motion that turns the gripper: how far its z axis may tilt from the
    // vertical (the held object must not fall out) and how fast it may turn.
    double maxTilt_deg = 75.0;
    double maxTurnRate_degps = 45.0;
};

struct MotionCommand {
    std::vector<Eigen::Vector3d> waypoints_m;  // world frame; the gripper moves through them in order
    double speed_mps = 0.1;
    double acceleration_mps2 = 0.25;  // at the start and end of each segment
    // The gripper's orientation at each waypoint (world frame), turned smoothly along each segment;
    // empty: the orientation is held as it is (translation only, the paper's motions).
    std::vector<Eigen::Quaterniond> orientations;
};

// Empty when the command is within the limits, otherwise a message naming the offending value.
std::string checkMotion(const MotionCommand& command, const ArmLimits& limits);
// The orientation part of checkMotion: one unit orientation per waypoint, none tilted beyond
// limits.maxTilt_deg, no segment turning faster than limits.maxTurnRate_degps at the speed.
std::string checkTurns(const MotionCommand& command, const ArmLimits& limits);

// The square of the paper: side `side_m` in the vertical x-z plane through `centre`, starting at
// the lower-left corner and returning to it.
MotionCommand squarePath(const Eigen::Vector3d& centre, double side_m, double speed_mps);

class Arm {
public:
    virtual ~Arm() = default;
    virtual std::string name() const = 0;
    virtual ArmState state() const = 0;  // as the arm reports it (may lag and be noisy)
    virtual const ArmLimits& limits() const = 0;
    // Throws heft::Error (and moves nothing) when the command breaks a limit.
    virtual void execute(const MotionCommand& command) = 0;
    virtual void stop() = 0;  // emergency stop: holds the current position
    virtual bool busy() const = 0;
    // The pose at time t_s (the camera's clock), for frames that arrive between arm reports.
    virtual std::optional<ArmState> stateAt(double /*t_s*/) const { return state(); }
    // Why the arm stopped on its own (a lost connection, a refused command); empty when all is well.
    virtual std::string fault() const { return {}; }
    virtual bool connected() const { return true; }
};

// Waits until the arm has finished its move and holds still. Throws heft::Error, the arm
// stopped, when stopRequested() says so, when `what` takes longer than timeout_s, and when the arm
// faults or loses its connection. `whileMoving` runs between looks (default: a 10 ms sleep).
void waitUntilStill(Arm& arm, double timeout_s, const std::string& what, const std::function<bool()>& stopRequested = {},
                    const std::function<void()>& whileMoving = {});

}  // namespace heft::hw
