#pragma once
// A live teaching rig: a camera (any source `heft record` takes but the simulator and
// recordings), an arm through its driver, and the hand-eye file that says where the camera stands
// in the arm's base frame. Everything is checked before anything moves: the hand-eye file is
// there and made for this camera, the camera delivers, the arm answers. The session's motion is
// commanded through the arm's driver; the camera-arm time offset is measured once per session
// with a short move of the gripper, reported and used to pair each frame with the arm's state.
#include "core/calib/hand_eye_file.h"
#include "core/teach/clock_offset.h"
#include "core/teach/teaching_engine.h"
#include "hw/arm.h"
#include "hw/settings.h"
#include "hw/stereo_source.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace heft::hw {

class ContinuousSource;

struct LiveRigRequest {
    std::string camera;    // a --source spec (uvc:, stream:, ...)
    std::string calib;     // the camera's stereo calibration
    double cameraFps = 0;  // a stream's nominal rate (0: measured)
    std::string arm;       // jsonl:HOST:PORT or ur:HOST
    std::string handEye;   // the file `heft calibrate-hand-eye` wrote
    std::optional<Eigen::Vector3d> centre;  // of the teaching path (default: the gripper stands at its start)
};

// True when `source` names a live camera (uvc:, stream:): one a live arm teaches with. Datasets
// (euroc:, folder:, ...) carry no arm states and teach nothing.
bool isLiveCamera(const std::string& source);

class LiveRig {
public:
    // Throws heft::Error naming what is missing or wrong (no arm, no hand-eye file and the command
    // that makes one, a file for another camera, a camera or arm that does not answer).
    LiveRig(const LiveRigRequest& request, const Settings& settings);
    ~LiveRig();
    StereoSource& camera();
    Arm& arm() { return *arm_; }
    const HandEyeFile& handEye() const { return handEye_; }
    const StereoCalibration& calibration() const { return calibration_; }  // of the rectified frames
    std::string description() const;

    // The session's teaching motion (sim.motion, its speed, side and turns) at this arm: from where
    // the gripper stands, the path's start, or around the request's centre.
    MotionCommand teachingMotion(const sim::SimParams& motion) const;
    // Moves the gripper to the motion's start when it is not there (waiting until it is).
    void approach(const MotionCommand& motion, const std::function<bool()>& stopRequested);
    // The gripper moved up and back by `lift_m` while the camera watches: the camera's delay
    // behind the arm's states, kept for stateFor(). Throws heft::Error when it cannot be measured.
    ClockOffsetEstimate measureOffset(double speed_mps, const std::function<bool()>& stopRequested, double lift_m = 0.04);
    // The arm's state a frame captured at this clock shows.
    std::optional<ArmState> stateFor(double captureClock_s) const;
    std::optional<double> offset_s() const { return offset_; }
    SessionSetup setup(const MotionCommand& motion, SessionKind kind, std::shared_ptr<const ArmDatabase> armDatabase) const;
    // After a stop: what the arm reports (its position once it holds still).
    std::string stopReport();

private:
    std::unique_ptr<ContinuousSource> camera_;
    std::unique_ptr<Arm> arm_;
    HandEyeFile handEye_;
    StereoCalibration calibration_;
    LiveRigRequest request_;
    std::optional<double> offset_;
};

}  // namespace heft::hw
