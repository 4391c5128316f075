// heft calibrate-hand-eye: where the camera stands in the arm's base frame, from a board the
// gripper holds, moved through poses Heft plans (or from a recording of such samples).
#include "app/arm_motion.h"
#include "app/chessboard_args.h"
#include "app/cli_session.h"
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/calib/hand_eye.h"
#include "core/calib/hand_eye_file.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/recording.h"
#include "hw/session/hand_eye_session.h"
#include "hw/sim/served_truth.h"
#include "hw/source_spec.h"

#include "core/io/transform_json.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace heft::app {

namespace {

hw::HandEyePlan planFromArgs(const Args& args) {
    hw::HandEyePlan p;
    p.poses = args.getInt("poses", p.poses, 3, 200);
    p.rotateAbout = args.get("rotate-about", p.rotateAbout);
    p.turn_deg = args.getDouble("turn", p.turn_deg, 1, 60, "deg");
    p.spread_m = args.getDouble("spread", p.spread_m, 0, 1, "m");
    p.speed_mps = args.getDouble("speed", p.speed_mps, 0.001, 1, "m/s");
    p.settle_s = args.getDouble("settle-s", p.settle_s, 0, 10, "s");
    return p;
}

}  // namespace

int runCalibrateHandEye(int argc, char** argv) {
    Args args = argsFor("calibrate-hand-eye", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    ChessboardSpec board = chessboardFromArgs(args);
    HandEyeLimits limits;
    limits.maxResidual_mm = args.getDouble("max-residual-mm", limits.maxResidual_mm, 0.01, 1000, "mm");
    limits.maxResidual_deg = args.getDouble("max-residual-deg", limits.maxResidual_deg, 0.001, 90, "deg");
    const std::string out = args.require("out");
    checkWritable(out);
    if (args.has("json")) checkWritable(args.require("json"));
    args.refuseTogether("recording", "arm");
    args.refuseTogether("recording", "source");

    std::vector<HandEyeSample> samples;
    std::optional<HandEyeResult> solved;
    StereoCalibration calib;
    std::string armName, cameraName, source;
    if (args.has("recording")) {
        hw::RecordingSource rec(args.require("recording"));
        calib = rec.calibration();
        samples = hw::handEyeSamplesFrom(rec);
        armName = "recorded", cameraName = rec.description();
        if (samples.empty()) throw Error(args.require("recording") + " holds no frame with an arm pose");
    } else {
        if (!args.has("arm") || !args.has("source"))
            throw Error("give the arm and the camera (--arm SPEC --source CAMERA --calib FILE), or --recording DIR");
        source = args.require("source");
        hw::SourceOptions o;
        o.calib = args.get("calib", "");
        o.cameraFps = args.getDouble("camera-fps", 0, 0, 1000, "Hz");
        std::optional<Eigen::Vector3d> centre;
        if (args.has("centre")) centre = parsePoint(args.require("centre"), "--centre");
        installInterruptHandler();
        hw::HandEyeHooks hooks;
        hooks.progress = [](const std::string& l) { progress(l); };
        hooks.stopRequested = [] { return interrupted(); };
        hw::LiveHandEye live = hw::calibrateHandEyeAt(args.require("arm"), source, o, settings, planFromArgs(args), centre, board,
                                                      limits, hooks, args.get("record", ""));
        progressDone();
        solved = live.result, calib = live.calibration, armName = live.arm, cameraName = live.camera;
    }
    if (!solved) solved = solveHandEye(samples, calib, board, limits);
    const HandEyeResult& r = *solved;
    nlohmann::json perPose = nlohmann::json::array();
    for (const auto& p : r.poses) {
        nlohmann::json j = {{"pose", p.name}, {"used", p.used}};
        if (p.used) j.update({{"residual_mm", p.position_mm}, {"residual_deg", p.rotation_deg}, {"right_error_px", p.rightError_px}});
        else j["skipped"] = p.skipped;
        perPose.push_back(j);
        std::fprintf(stderr, "  %-10s %s\n", p.name.c_str(),
                     p.used ? (std::to_string(p.position_mm).substr(0, 5) + " mm  " + std::to_string(p.rotation_deg).substr(0, 5) + " deg").c_str()
                            : ("skipped: " + p.skipped).c_str());
    }
    nlohmann::json methods = nlohmann::json::array();
    for (const auto& m : r.methods) methods.push_back({{"method", m.method}, {"residual_mm", m.residual_mm}, {"residual_deg", m.residual_deg}});
    nlohmann::json doc = {{"poses_used", r.posesUsed},         {"poses_skipped", r.posesSkipped},
                          {"residual_mm", r.residual_mm},      {"residual_deg", r.residual_deg},
                          {"method", r.method},                {"methods", methods},
                          {"poses", perPose},                  {"base_from_camera", transformJson(r.baseFromCamera)},
                          {"gripper_from_board", transformJson(r.gripperFromBoard)}, {"out", r.refused.empty() ? out : ""},
                          {"refused", r.refused}};
    if (auto truth = hw::sim::servedTruth(source)) {  // sim-serve says where its camera truly is
        doc["truth_error_mm"] = translationError_mm(r.baseFromCamera, truth->baseFromCamera);
        doc["truth_error_deg"] = rotationError_deg(r.baseFromCamera, truth->baseFromCamera);
    }
    if (args.has("json")) writeJson(doc, args.require("json"));
    if (!r.refused.empty()) throw Error("hand-eye calibration refused, nothing written: " + r.refused);
    saveHandEye(handEyeFileFor(r, calib, armName, cameraName), out);
    const Eigen::Vector3d c = r.baseFromCamera.translation();
    std::printf("hand-eye (%s): the camera at (%.4f, %.4f, %.4f) m in the arm's base frame; %d poses used, %d skipped; "
                "median residual %.2f mm, %.3f deg; written to %s\n",
                r.method.c_str(), c.x(), c.y(), c.z(), r.posesUsed, r.posesSkipped, r.residual_mm, r.residual_deg, out.c_str());
    if (doc.contains("truth_error_mm"))
        std::printf("against the simulator's truth: %.2f mm, %.3f deg\n", doc["truth_error_mm"].get<double>(),
                    doc["truth_error_deg"].get<double>());
    return 0;
}

}  // namespace heft::app
