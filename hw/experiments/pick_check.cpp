#include "hw/experiments/pick_check.h"

#include "core/calib/hand_eye_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/eval/statistics.h"
#include "core/recog/recognizer.h"
#include "core/recog/stereo_scene.h"
#include "core/stereo_matcher.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/net/http_get.h"
#include "hw/session/hand_eye_session.h"
#include "hw/sim/served_truth.h"
#include "hw/sim/sim_rig.h"
#include "hw/source_spec.h"
#include "hw/sources/continuous_source.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

namespace heft::hw::experiments {

namespace {

constexpr double kPickSpeed_mps = 0.2;
constexpr int kFramesTried = 10;   // frames looked at after a placement before it counts as not found
constexpr int kFramesAveraged = 5;  // detections looked at for the pose the gripper is sent to
constexpr double kAgree_mm = 10, kAgree_deg = 10;  // two frames' poses of one still object agree this well
constexpr int kAgreeing = 3;  // of them, at least this many must agree
// Where the gripper waits while the camera looks: high at the side, out of the view of the table.
const Eigen::Vector3d kPark(0.3, 0.05, 0.6);

// Poses of one still object: the median position per axis, the mean rotation (quaternions of
// one sign).
Eigen::Isometry3d meanPose(const std::vector<Eigen::Isometry3d>& poses) {
    std::vector<double> x, y, z;
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    const Eigen::Quaterniond first(poses.front().linear());
    for (const auto& p : poses) {
        x.push_back(p.translation().x()), y.push_back(p.translation().y()), z.push_back(p.translation().z());
        Eigen::Quaterniond qi(p.linear());
        if (qi.dot(first) < 0) qi.coeffs() *= -1;
        q += qi.coeffs();
    }
    Eigen::Quaterniond mean;
    mean.coeffs() = q.normalized();
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = mean.toRotationMatrix();
    out.translation() = Eigen::Vector3d(eval::median(x), eval::median(y), eval::median(z));
    return out;
}

// The still object's pose in the base frame from several frames: `seen`, each frame's
// object-frame detection; `agreeing`, the largest group within kAgree of each other. Nothing
// unless at least kAgreeing frames agree (a lone fit is not sent to the arm).
std::optional<Eigen::Isometry3d> recogniseStill(StereoSource& camera, const Recognizer& recognizer,
                                                const StereoFeatureExtractor& extractor, const StereoCalibration& calib,
                                                const HandEyeFile& handEye, const std::string& object,
                                                std::vector<Eigen::Isometry3d>& seen, std::vector<Eigen::Isometry3d>& agreeing) {
    for (int f = 0; f < kFramesTried && int(seen.size()) < kFramesAveraged; ++f) {
        auto frame = camera.next();
        if (!frame) throw Error("pick check: the camera ended");
        Recognition r = recognizer.recognize(stereoScene(extractor.process(frame->left, frame->right), calib.fx(), frame->left.size()));
        for (const Detection& d : r.detections)
            if (d.object == object && d.pose && recognizer.features().cameraFromGripperOf.count(d.view)) {
                seen.push_back(handEye.baseFromCamera * *d.pose);  // the object's frame: the gripper's as it held it
                break;
            }
    }
    for (const auto& a : seen) {
        std::vector<Eigen::Isometry3d> group;
        for (const auto& b : seen)
            if (translationError_mm(a, b) < kAgree_mm && rotationError_deg(a, b) < kAgree_deg) group.push_back(b);
        if (group.size() > agreeing.size()) agreeing = group;
    }
    if (int(agreeing.size()) < kAgreeing) return std::nullopt;
    return meanPose(agreeing);
}

void moveAndWait(Arm& arm, const Eigen::Vector3d& to, ExperimentProgress& progress) {
    ArmState s = arm.state();
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = s.orientation.toRotationMatrix();
    target.translation() = to;
    MotionCommand move = moveToPose(s, target, kPickSpeed_mps, arm.limits());
    arm.execute(move);
    waitUntilStill(arm, 3 * plannedDuration(move, s.position_m) + 5, "the pick check's move", [&progress] { return progress.stopRequested(); });
}

}  // namespace

PickResult runPickCheck(const PickCheck& check, const sim::SimServeProcess& rig, const Settings& settings, ExperimentProgress& progress) {
    SourceOptions o;
    o.calib = rig.calib;
    OpenedSource opened = openSource(rig.camera, settings, o);
    const StereoCalibration calib = opened.source->calibration().rectifiedGeometry();
    ContinuousSource camera(std::move(opened.source), 1);
    // The served rig's gripper reaches down to 3 cm above the table (its scene's workspace), the
    // centre of a cube standing there; the driver's default keeps 5 cm.
    DriverParams driver = settings.driver;
    driver.workspace_min_z_m = std::min(driver.workspace_min_z_m, 0.03);
    std::unique_ptr<Arm> arm = connectArm(rig.arm, driver);
    const HandEyeFile handEye = loadHandEye(check.handEye);
    db::ObjectDatabase database(check.database, db::ObjectDatabase::Access::ReadOnly);
    Recognizer recognizer(database.objectFeatures(), settings.recog);
    StereoFeatureExtractor extractor(settings.sift, settings.stereo, calib);
    const std::string placeUrl = rig.truth.substr(0, rig.truth.rfind('/')) + "/place";
    const double settle_s = sim::servedTruthOffset(rig.truth) + 0.4;  // the camera shows the new scene by then
    const double halfCube = sim::loadScene(settings.sim).cubeSize / 2;

    std::mt19937 rng(check.seed * 7919u + 101u);
    std::uniform_real_distribution<double> ux(-0.2, 0.2), uy(-0.28, -0.1), uyaw(-check.maxYaw_deg, check.maxYaw_deg);
    PickResult result;
    result.placements = check.placements;
    std::vector<double> positionErrors_mm, rotationErrors_deg, gripperErrors_mm;
    moveAndWait(*arm, kPark, progress);
    for (int i = 0; i < check.placements; ++i) {
        const double x = ux(rng), y = uy(rng), yaw = uyaw(rng);
        char query[160];
        std::snprintf(query, sizeof query, "?object=0&x=%.4f&y=%.4f&yaw=%.2f", x, y, yaw);
        if (!net::httpGet(placeUrl + query, 2.0)) throw Error("pick check: the served rig did not take the placement " + placeUrl + query);
        std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));
        camera.discardWaiting();
        Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
        truth.linear() = Eigen::AngleAxisd(yaw * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        truth.translation() = Eigen::Vector3d(x, y, halfCube);
        progress.stopIfAsked();
        PickPlacement row;
        row.x = x, row.y = y, row.yaw_deg = yaw;
        std::vector<Eigen::Isometry3d> seen, agreeing;
        std::optional<Eigen::Isometry3d> detected = recogniseStill(camera, recognizer, extractor, calib, handEye, check.object, seen, agreeing);
        row.framesAgreeing = agreeing.size();
        for (const auto& p : seen) row.frames.emplace_back(translationError_mm(p, truth), rotationError_deg(p, truth));
        if (detected) {
            ++result.recognised;
            const double e = translationError_mm(*detected, truth), a = rotationError_deg(*detected, truth);
            positionErrors_mm.push_back(e), rotationErrors_deg.push_back(a);
            row.positionError_mm = e, row.rotationError_deg = a;
            // The gripper sent where the object was recognised; how near the true object it ends.
            if (arm->limits().workspace_m.contains(detected->translation())) {
                moveAndWait(*arm, detected->translation(), progress);
                const double g = (arm->state().position_m - truth.translation()).norm() * 1000;
                gripperErrors_mm.push_back(g);
                row.gripperSent = true, row.gripperError_mm = g;
                if (g <= 10) ++result.within1cm;
                moveAndWait(*arm, kPark, progress);
            } else {
                row.why = "the recognised position lies outside the arm's workspace";
            }
        } else {
            row.why = seen.empty() ? "not recognised in " + std::to_string(kFramesTried) + " frames"
                                      : "the frames' poses do not agree (" + std::to_string(agreeing.size()) + " of " +
                                            std::to_string(seen.size()) + ")";
        }
        result.perPlacement.push_back(std::move(row));
        progress.line("pick check: placement " + std::to_string(i + 1) + " of " + std::to_string(check.placements) + ", " +
                      std::to_string(result.within1cm) + " within 1 cm");
    }
    result.medianPositionError_mm = eval::median(positionErrors_mm), result.medianRotationError_deg = eval::median(rotationErrors_deg);
    result.medianGripperError_mm = eval::median(gripperErrors_mm);
    return result;
}

nlohmann::json toJson(const PickResult& r) {
    nlohmann::json placements = nlohmann::json::array();
    for (const PickPlacement& p : r.perPlacement) {
        nlohmann::json row = {{"x", p.x}, {"y", p.y}, {"yaw_deg", p.yaw_deg}, {"frames_agreeing", p.framesAgreeing}};
        nlohmann::json frames = nlohmann::json::array();  // each frame's detection against truth
        for (const auto& [mm, deg] : p.frames) frames.push_back({{"position_error_mm", mm}, {"rotation_error_deg", deg}});
        row["frames"] = frames;
        if (p.positionError_mm) row.update({{"position_error_mm", *p.positionError_mm}, {"rotation_error_deg", *p.rotationError_deg}});
        if (p.gripperError_mm) row["gripper_error_mm"] = *p.gripperError_mm;
        else if (p.positionError_mm) row["gripper_error_mm"] = nullptr;
        if (!p.why.empty()) row["why"] = p.why;
        placements.push_back(row);
    }
    nlohmann::json j = {{"placements", r.placements},
                        {"recognised", r.recognised},
                        {"within_1cm", r.within1cm},
                        {"median_position_error_mm", r.medianPositionError_mm},
                        {"median_rotation_error_deg", r.medianRotationError_deg},
                        {"median_gripper_error_mm", r.medianGripperError_mm},
                        {"per_placement", placements}};
    if (r.graspsTaught_deg) j["grasps_taught_deg"] = *r.graspsTaught_deg;
    return j;
}

}  // namespace heft::hw::experiments
