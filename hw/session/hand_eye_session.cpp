#include "hw/session/hand_eye_session.h"

#include "core/error.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/recording.h"
#include "hw/sources/continuous_source.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

namespace heft::hw {

namespace {

constexpr double kDeg = M_PI / 180.0;

// The radical inverse of i in a prime base: a low-discrepancy sequence in [0, 1) whose points
// spread the poses evenly however many are asked for.
double halton(int i, int base) {
    double f = 1, r = 0;
    for (int n = i; n > 0; n /= base) {
        f /= base;
        r += f * (n % base);
    }
    return r;
}

std::string vectorText(const Eigen::Vector3d& v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f) m", v.x(), v.y(), v.z());
    return buf;
}

}  // namespace

Eigen::Isometry3d poseOf(const ArmState& s) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = s.orientation.normalized().toRotationMatrix();
    T.translation() = s.position_m;
    return T;
}

std::vector<Eigen::Isometry3d> planHandEyePoses(const HandEyePlan& plan, const Eigen::Vector3d& centre,
                                                const Eigen::Quaterniond& start, const ArmLimits& limits) {
    if (plan.poses < 3 || plan.poses > 200) throw Error("--poses: " + std::to_string(plan.poses) + " is not 3 to 200");
    const std::string& axes = plan.rotateAbout;
    if (axes != "none" && (axes.empty() || axes.find_first_not_of("xyz") != std::string::npos))
        throw Error("--rotate-about: '" + axes + "' is not a set of the axes x, y, z (or none)");
    auto turns = [&](char a) { return axes.find(a) != std::string::npos; };
    std::vector<Eigen::Isometry3d> poses;
    for (int i = 1; i <= plan.poses; ++i) {
        // Each coordinate its own prime base: positions and turns spread independently.
        auto spread = [&](int base) { return 2.0 * halton(i, base) - 1.0; };
        Eigen::Vector3d offset(spread(2), spread(3), spread(5));
        Eigen::Vector3d angle_deg(turns('x') ? spread(7) : 0, turns('y') ? spread(11) : 0, turns('z') ? spread(13) : 0);
        angle_deg *= plan.turn_deg;
        Eigen::Quaterniond turn = Eigen::AngleAxisd(angle_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(angle_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(angle_deg.x() * kDeg, Eigen::Vector3d::UnitX());
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = (start.normalized() * turn).toRotationMatrix();
        T.translation() = centre + plan.spread_m * offset;
        if (!limits.workspace_m.contains(T.translation()))
            throw Error("hand-eye pose " + std::to_string(i) + " at " + vectorText(T.translation()) +
                        " lies outside the arm's workspace: move the board's centre (--centre) or reduce --spread");
        double tilt = std::acos(std::clamp((T.linear() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)) / kDeg;
        if (tilt > limits.maxTilt_deg)
            throw Error("hand-eye pose " + std::to_string(i) + " tilts the gripper " + std::to_string(tilt) +
                        " deg, beyond the arm's limit: reduce --turn");
        poses.push_back(T);
    }
    if (std::string why = degeneratePoses(poses); !why.empty()) throw Error("hand-eye plan refused: " + why);
    return poses;
}

MotionCommand moveToPose(const ArmState& from, const Eigen::Isometry3d& to, double speed_mps, const ArmLimits& limits) {
    MotionCommand m;
    m.waypoints_m = {from.position_m, to.translation()};
    m.orientations = {from.orientation.normalized(), Eigen::Quaterniond(to.linear()).normalized()};
    double length = (to.translation() - from.position_m).norm();
    double turn_deg = m.orientations[0].angularDistance(m.orientations[1]) / kDeg;
    double speed = std::min(speed_mps, limits.maxSpeed_mps);
    // The wrist may turn at most at 80% of its limit along the move.
    if (turn_deg > 1e-6 && length > 0) speed = std::min(speed, length * 0.8 * limits.maxTurnRate_degps / turn_deg);
    m.speed_mps = std::max(speed, 1e-4);
    return m;
}

std::vector<HandEyeSample> captureHandEyeSamples(Arm& arm, ContinuousSource& camera, const std::vector<Eigen::Isometry3d>& poses,
                                                 const HandEyePlan& plan, const HandEyeHooks& hooks, RecordingWriter* record) {
    std::vector<HandEyeSample> samples;
    try {
        for (size_t i = 0; i < poses.size(); ++i) {
            MotionCommand move = moveToPose(arm.state(), poses[i], plan.speed_mps, arm.limits());
            arm.execute(move);  // refused whole when it breaks a limit
            waitUntilStill(arm, 3 * plannedDuration(move, arm.state().position_m) + 5,
                           "the move to hand-eye pose " + std::to_string(i + 1), hooks.stopRequested);
            // The camera catches up with the arm at rest; the frames from before are not this pose's.
            std::this_thread::sleep_for(std::chrono::duration<double>(plan.settle_s));
            camera.discardWaiting();
            std::optional<StereoFrame> frame = camera.next();
            if (!frame) throw Error(camera.description() + " ended");
            ArmState state = arm.state();
            frame->arm = state;
            HandEyeSample s{"pose " + std::to_string(i + 1), poseOf(state), frame->left, frame->right};
            if (record) record->write(*frame, nullptr);
            if (hooks.onSample) hooks.onSample(int(i), s);
            samples.push_back(std::move(s));
            if (hooks.progress) hooks.progress("hand-eye: pose " + std::to_string(i + 1) + " of " + std::to_string(poses.size()));
        }
    } catch (...) {
        arm.stop();
        throw;
    }
    return samples;
}

LiveHandEye calibrateHandEyeAt(const std::string& armSpec, const std::string& cameraSpec, const SourceOptions& cameraOptions,
                               const Settings& settings, const HandEyePlan& plan, const std::optional<Eigen::Vector3d>& centre,
                               const ChessboardSpec& board, const HandEyeLimits& limits, const HandEyeHooks& hooks,
                               const std::string& recordDir) {
    OpenedSource opened = openSource(cameraSpec, settings, cameraOptions);
    if (opened.rig)
        throw Error("--source sim has its own arm; a hand-eye calibration runs on a live camera and arm "
                    "(heft sim-serve serves the simulated rig as both)");
    std::unique_ptr<Arm> arm = connectArm(armSpec, settings.driver);
    struct Held {  // the front end holds the arm until it goes, however this ends
        const HandEyeHooks& hooks;
        ~Held() {
            if (hooks.armReady) hooks.armReady(nullptr);
        }
    } held{hooks};
    if (hooks.armReady) hooks.armReady(arm.get());
    LiveHandEye out;
    out.calibration = opened.source->calibration().rectifiedGeometry();
    const ArmState start = arm->state();
    // Planned and checked (limits, degeneracy) before anything moves.
    std::vector<Eigen::Isometry3d> poses = planHandEyePoses(plan, centre.value_or(start.position_m), start.orientation, arm->limits());
    std::unique_ptr<RecordingWriter> record;
    if (!recordDir.empty()) {
        RecordingMeta meta;
        meta.description = opened.source->description() + " (hand-eye samples)";
        meta.frameRate_hz = opened.source->frameRate_hz();
        meta.workspace = arm->limits().workspace_m;
        record = std::make_unique<RecordingWriter>(recordDir, opened.source->calibration(), meta, nullptr);
    }
    ContinuousSource camera(std::move(opened.source), 1);  // read without pause: a frame after the settle is fresh
    std::vector<HandEyeSample> samples = captureHandEyeSamples(*arm, camera, poses, plan, hooks, record.get());
    out.result = solveHandEye(samples, out.calibration, board, limits);
    out.arm = arm->name() + " " + armSpec;
    out.camera = camera.description();
    return out;
}

std::vector<HandEyeSample> handEyeSamplesFrom(StereoSource& recording) {
    std::vector<HandEyeSample> samples;
    while (auto f = recording.next()) {
        if (!f->arm) continue;
        samples.push_back({"frame " + std::to_string(f->index), poseOf(*f->arm), f->left, f->right});
    }
    return samples;
}

}  // namespace heft::hw
