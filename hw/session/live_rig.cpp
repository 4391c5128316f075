#include "hw/session/live_rig.h"

#include "core/error.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/motions.h"
#include "hw/session/hand_eye_session.h"
#include "hw/sim/sim_rig.h"
#include "hw/source_spec.h"
#include "hw/sources/continuous_source.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

namespace heft::hw {

namespace {
constexpr double kMaxOffset_s = 1.0;     // the camera-arm offsets searched: no usable camera is later
constexpr double kAtStart_m = 0.005;     // the gripper this near the path's start is there
constexpr double kStillBefore_s = 0.3;   // frames of the arm at rest before the measuring move
}  // namespace

bool isLiveCamera(const std::string& source) { return source.rfind("uvc:", 0) == 0 || source.rfind("stream:", 0) == 0; }

LiveRig::LiveRig(const LiveRigRequest& request, const Settings& settings) : request_(request) {
    if (request.arm.empty())
        throw Error("--source " + request.camera + ": a live camera teaches with a live arm that moves the object (--arm jsonl:HOST:PORT|ur:HOST); "
                    "without one, record first with `heft record` and teach from the recording");
    if (request.handEye.empty())
        throw Error("a live arm needs to know where the camera stands in its base frame (--hand-eye FILE): make the file with "
                    "`heft calibrate-hand-eye --arm " + request.arm + " --source " + request.camera +
                    " --calib CALIB.yml --out hand_eye.yml`");
    handEye_ = loadHandEye(request.handEye);
    SourceOptions o;
    o.calib = request.calib;
    o.cameraFps = request.cameraFps;
    OpenedSource opened = openSource(request.camera, settings, o);
    if (opened.rig) throw Error("--source sim has its own arm: a live session takes a live camera");
    camera_ = std::make_unique<ContinuousSource>(std::move(opened.source));
    calibration_ = camera_->calibration().rectifiedGeometry();
    if (std::string why = handEyeCameraMismatch(handEye_, calibration_); !why.empty()) throw Error(why);
    arm_ = connectArm(request.arm, settings.driver);
}

StereoSource& LiveRig::camera() { return *camera_; }

LiveRig::~LiveRig() {
    if (arm_ && arm_->busy()) arm_->stop();
}

// Everything a stored session needs to be understood later without the files: the rectified
// geometry the frames had, the whole hand-eye transform, and the measured offset.
std::string LiveRig::description() const {
    char offset[48] = "";
    if (offset_) std::snprintf(offset, sizeof offset, ", camera-arm offset %.3f s", *offset_);
    char geometry[128];
    std::snprintf(geometry, sizeof geometry, " (rectified %dx%d, fx %.2f px, baseline %.5f m)", calibration_.imageSize().width,
                  calibration_.imageSize().height, calibration_.fx(), calibration_.baseline_m());
    std::string transform = "base_from_camera [";
    const Eigen::Matrix4d m = handEye_.baseFromCamera.matrix();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) {
            char v[32];
            std::snprintf(v, sizeof v, "%s%.6f", c == 0 ? (r == 0 ? "" : "; ") : " ", m(r, c));
            transform += v;
        }
    transform += "]";
    return "live: camera " + camera_->description() + ", arm " + arm_->name() + " " + request_.arm + ", calibration " +
           calibration_.origin() + geometry + ", hand-eye " + handEye_.path + " (" + handEye_.created + ", " + handEye_.method +
           ", " + transform + ")" + offset;
}

MotionCommand LiveRig::teachingMotion(const sim::SimParams& p) const {
    double side = p.path_side_m > 0 ? p.path_side_m : sim::loadScene(p).pathSide;
    // The teaching path starts at its lower-left corner (hw/motions.h): the gripper stands there,
    // unless a centre is given.
    Eigen::Vector3d centre = request_.centre.value_or(arm_->state().position_m + Eigen::Vector3d(side / 2, 0, side / 2));
    return hw::teachingMotion(p.motion, centre, side, p.arm_speed_mps, {p.turn_step_deg, p.tilt_deg});
}

void LiveRig::approach(const MotionCommand& motion, const std::function<bool()>& stopRequested) {
    ArmState s = arm_->state();
    const Eigen::Vector3d start = motion.waypoints_m.front();
    Eigen::Quaterniond orientation = motion.orientations.empty() ? s.orientation : motion.orientations.front();
    if ((s.position_m - start).norm() < kAtStart_m && s.orientation.angularDistance(orientation) < 0.01) return;
    Eigen::Isometry3d to = Eigen::Isometry3d::Identity();
    to.linear() = orientation.toRotationMatrix();
    to.translation() = start;
    MotionCommand move = moveToPose(s, to, motion.speed_mps, arm_->limits());
    arm_->execute(move);
    waitUntilStill(*arm_, 3 * plannedDuration(move, s.position_m) + 5, "the move to the path's start", stopRequested);
}

ClockOffsetEstimate LiveRig::measureOffset(double speed_mps, const std::function<bool()>& stopRequested, double lift_m) {
    // The arm's history must reach back over the offsets searched before the first frame.
    std::this_thread::sleep_for(std::chrono::duration<double>(kMaxOffset_s));
    const ArmState start = arm_->state();
    MotionCommand lift;
    lift.waypoints_m = {start.position_m, start.position_m + Eigen::Vector3d(0, 0, lift_m), start.position_m};
    lift.speed_mps = std::min(speed_mps, arm_->limits().maxSpeed_mps);
    if (std::string bad = checkMotion(lift, arm_->limits()); !bad.empty())
        throw Error("the camera-arm offset is measured with a " + std::to_string(int(lift_m * 100)) +
                    " cm lift of the gripper, which the arm refuses: " + bad);
    camera_->discardWaiting();  // frames from before the wait show the arm at rest anyway
    std::vector<ClockOffsetFrame> frames;
    auto grab = [&] {
        auto f = camera_->next();
        if (!f) throw Error(camera_->description() + " ended while the camera-arm offset was measured");
        cv::Mat grey;
        cv::cvtColor(f->left, grey, cv::COLOR_BGR2GRAY);
        frames.push_back({grey, camera_->captureClock_s().value_or(NetworkArm::now())});
    };
    const double t0 = NetworkArm::now();
    while (NetworkArm::now() - t0 < kStillBefore_s) grab();
    arm_->execute(lift);
    waitUntilStill(*arm_, 3 * plannedDuration(lift, start.position_m) + 5, "the lift that measures the camera-arm offset",
                   stopRequested, grab);  // frames taken all along the move
    // The camera shows the end of the move up to the largest offset later.
    const double stopped = NetworkArm::now();
    while (NetworkArm::now() - stopped < kMaxOffset_s) grab();
    const Eigen::Isometry3d cameraFromBase = handEye_.baseFromCamera.inverse();
    const StereoCalibration& c = calibration_;
    auto pixel = [&](double t) -> std::optional<cv::Point2d> {
        auto s = arm_->stateAt(t);
        if (!s) return std::nullopt;
        Eigen::Vector3d X = cameraFromBase * s->position_m;
        if (X.z() <= 0) return std::nullopt;
        return cv::Point2d(c.fx() * X.x() / X.z() + c.cxLeft(), c.fy() * X.y() / X.z() + c.cy());
    };
    ClockOffsetEstimate e = estimateClockOffset(frames, pixel, kMaxOffset_s);
    offset_ = e.offset_s;
    return e;
}

std::optional<ArmState> LiveRig::stateFor(double captureClock_s) const {
    return arm_->stateAt(captureClock_s - offset_.value_or(0.0));
}

SessionSetup LiveRig::setup(const MotionCommand& motion, SessionKind kind, std::shared_ptr<const ArmDatabase> armDatabase) const {
    SessionSetup s;
    s.kind = kind;
    s.calibration = calibration_;
    s.frameRate_hz = camera_->frameRate_hz();
    s.commandedSpeed_mps = motion.speed_mps;
    s.workspace = arm_->limits().workspace_m;
    s.worldFromCamera = handEye_.baseFromCamera;  // the arm's base frame is the session's world
    s.pairedAtMeasuredOffset = offset_.has_value();
    s.armDatabase = std::move(armDatabase);
    return s;
}

std::string LiveRig::stopReport() {
    for (int i = 0; i < 50 && arm_->connected() && arm_->state().moving; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const ArmState s = arm_->state();
    char where[96];
    std::snprintf(where, sizeof where, " at (%.3f, %.3f, %.3f) m", s.position_m.x(), s.position_m.y(), s.position_m.z());
    if (!arm_->connected()) return "; " + arm_->name() + " is not connected (" + arm_->fault() + ")";
    return s.moving ? "; " + arm_->name() + " still reports moving" : "; " + arm_->name() + " reports it stopped" + std::string(where);
}

}  // namespace heft::hw
