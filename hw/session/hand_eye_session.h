#pragma once
// Hand-eye calibration at the arm, for every front end (`heft calibrate-hand-eye`, the window):
// poses planned inside the arm's limits, turned about different axes from where the operator put
// the board (facing the camera), the arm moved through them, and at each one a frame taken once
// the arm has stopped and the camera has caught up; then core/calib/hand_eye.h solves.
#include "core/calib/hand_eye.h"
#include "hw/arm.h"
#include "hw/settings.h"
#include "hw/source_spec.h"
#include "hw/stereo_source.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace heft::hw {

class ContinuousSource;
class RecordingWriter;

struct HandEyePlan {
    int poses = 15;
    std::string rotateAbout = "xyz";  // the gripper's axes the poses turn about: any of x, y, z, or "none"
    double turn_deg = 25;             // at most, about each axis
    double spread_m = 0.06;           // at most, from the centre along each axis
    double speed_mps = 0.08;          // of the moves (slower where a move turns the wrist)
    double settle_s = 1.0;            // after the arm stops, before the frame is taken (the camera's latency)
};

// The poses around `centre`, turned from `start`. Throws heft::Error naming the pose that leaves
// the arm's limits, or the plan when it cannot determine the problem (degeneratePoses), before
// anything moves.
std::vector<Eigen::Isometry3d> planHandEyePoses(const HandEyePlan& plan, const Eigen::Vector3d& centre,
                                                const Eigen::Quaterniond& start, const ArmLimits& limits);

// A move from where the arm stands to a pose: a straight line, the wrist turned along it, at the
// plan's speed or slower so that the turn stays within the arm's turn rate.
MotionCommand moveToPose(const ArmState& from, const Eigen::Isometry3d& to, double speed_mps, const ArmLimits& limits);

struct HandEyeHooks {
    std::function<void(const std::string&)> progress;
    std::function<bool()> stopRequested;  // the arm is stopped and heft::Error thrown
    // Each pose's frame as it is taken (the window shows the board seen).
    std::function<void(int pose, const HandEyeSample&)> onSample;
    // calibrateHandEyeAt: the arm once connected, and nullptr before it goes: a front end's
    // emergency stop stops it directly (Arm::stop is safe from any thread).
    std::function<void(Arm*)> armReady;
};

// Moves the arm through the poses and takes one sample at each (the first frame after the arm
// has stopped and plan.settle_s has passed). With `record`, each sample's
// frame (its arm state with it) is written too, so the calibration can be redone offline
// (--recording). Throws heft::Error when the arm faults or the camera fails (the arm stopped).
std::vector<HandEyeSample> captureHandEyeSamples(Arm& arm, ContinuousSource& camera, const std::vector<Eigen::Isometry3d>& poses,
                                                 const HandEyePlan& plan, const HandEyeHooks& hooks,
                                                 RecordingWriter* record = nullptr);

// The whole live calibration, as `heft calibrate-hand-eye` and `heft experiment live` run it: the
// camera opened and the arm connected, the poses planned about `centre` (default: where the
// gripper stands) and checked before anything moves, the samples taken (and recorded into
// recordDir when given), solved. Throws heft::Error.
struct LiveHandEye {
    HandEyeResult result;
    StereoCalibration calibration;  // of the rectified frames
    std::string arm, camera;        // as they named themselves
};
LiveHandEye calibrateHandEyeAt(const std::string& armSpec, const std::string& cameraSpec, const SourceOptions& camera,
                               const Settings& settings, const HandEyePlan& plan, const std::optional<Eigen::Vector3d>& centre,
                               const ChessboardSpec& board, const HandEyeLimits& limits, const HandEyeHooks& hooks,
                               const std::string& recordDir = {});

// The samples of a recording: every frame with an arm state.
std::vector<HandEyeSample> handEyeSamplesFrom(StereoSource& recording);

Eigen::Isometry3d poseOf(const ArmState& s);

}  // namespace heft::hw
