#pragma once
// Teaching motions (issue 22). The paper's square translates the held object, so one aspect of it
// is learned; the turning motions also turn the wrist, so that every side faces the camera:
// - turn: the square, the wrist turning about the gripper's vertical axis by `turnStep_deg` on
//   each of its equal segments, a full turn by the end;
// - all-aspect: the turn, then the square again with the gripper tilted about the camera's
//   horizontal axis, towards the camera (the top faces it) and away (the bottom does).
// Each segment both translates and turns, so that a feature on the object moves by at least the
// arm's speed (the snapshot rule's threshold) while its face turns.
#include "hw/arm.h"

#include <string>

namespace heft::hw {

struct TurnMotion {
    double turnStep_deg = 45.0;  // of the wrist per segment; must divide 90
    double tilt_deg = 70.0;      // all-aspect: towards and away from the camera
};

// "square", "turn" or "all-aspect"; throws heft::Error on another name or a step that does not divide 90.
MotionCommand teachingMotion(const std::string& kind, const Eigen::Vector3d& centre, double side_m, double speed_mps,
                             const TurnMotion& turn = {});
// The path length of a motion's waypoints (m).
double pathLength(const MotionCommand& motion);

// The rest of `motion` from `distance_m` along its path: its first waypoint is the point there
// (and its orientation the one the wrist has there, turned in proportion as the arm turns it),
// then the waypoints after it. A resumed session goes on from where the stopped one left off.
// At or beyond the path's end: the last waypoint alone (nothing left to move).
MotionCommand motionFrom(const MotionCommand& motion, double distance_m);

}  // namespace heft::hw
