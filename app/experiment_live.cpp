#include "app/experiment_live.h"

#include "app/cli_session.h"
#include "app/common.h"
#include "app/experiment_pick.h"
#include "app/json_file.h"
#include "core/calib/hand_eye_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/eval/feature_counts.h"
#include "core/eval/scorer.h"
#include "core/io/atomic_file.h"
#include "hw/session/batch_teaching.h"
#include "hw/session/hand_eye_session.h"
#include "hw/session/teaching_session.h"
#include "hw/sim/served_truth.h"
#include "hw/sim/sim_rig.h"
#include "hw/sim/sim_serve_process.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace heft::app {

namespace fs = std::filesystem;

namespace {

// The contract's faults: 80 ms latency, 10 ms jitter, 5% dropped frames, 0.5 s clock offset.
struct Faults {
    double latency_ms = 80, jitter_ms = 10, drop = 0.05, clockOffset_s = 0.5;
    std::vector<std::string> options() const {
        auto text = [](double v) {
            std::ostringstream s;
            s << v;
            return s.str();
        };
        return {"--latency-ms", text(latency_ms), "--jitter-ms", text(jitter_ms), "--drop", text(drop), "--clock-offset-s",
                text(clockOffset_s)};
    }
};

constexpr double kSecondGraspYaw_deg = 90;  // the pick check's second grasp: the faces the first one's fingers hid

std::string selfExecutable() { return fs::read_symlink("/proc/self/exe").string(); }

// The served rig's options: the experiment's own --set assignments (seed, path, ...) and the
// object it serves.
std::vector<std::string> served(const Args& args, const std::string& object, const Faults& faults) {
    std::vector<std::string> o = faults.options();
    for (const auto& a : args.assignments()) o.insert(o.end(), {"--set", a});
    o.insert(o.end(), {"--set", "sim.object=" + object});
    return o;
}

// One rendered frame of the served rig: its scene time and the gripper's true pose then.
struct TruePose {
    double clock_s;
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
};

std::vector<TruePose> readTruthLog(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<TruePose> poses;
    while (std::getline(in, line)) {
        double v[9];
        if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
                        &v[7], &v[8]) != 9 || v[8] == 0)
            continue;  // a frame the camera dropped never reached the session
        poses.push_back({v[0], {v[1], v[2], v[3]}, Eigen::Quaterniond(v[4], v[5], v[6], v[7]).normalized()});
    }
    if (poses.empty()) throw Error("experiment live: the served rig's truth log " + path.string() + " is empty");
    return poses;
}

// Evaluation of a live session: each snapshot's features labelled with the simulator's truth of
// the frame it came from, rendered again in-process. The frame is the served one whose scene time
// is nearest the snapshot's capture less the offset the rig injected (not the one the session
// estimated: the truth must not lean on what is being checked).
eval::FeatureCounts scoreLiveSnapshots(const std::vector<Snapshot>& snapshots, double estimatedOffset_s, double injectedOffset_s,
                                       const std::vector<TruePose>& truth, const hw::sim::SimParams& servedRig) {
    auto rig = hw::sim::makeSimRig(servedRig);
    eval::FeatureCounts counts;
    for (const Snapshot& s : snapshots) {
        const double sceneTime = s.time_s + estimatedOffset_s - injectedOffset_s;
        auto nearest = std::min_element(truth.begin(), truth.end(), [&](const TruePose& a, const TruePose& b) {
            return std::abs(a.clock_s - sceneTime) < std::abs(b.clock_s - sceneTime);
        });
        rig->arm().place(nearest->position, nearest->orientation);
        cv::Mat left, right;
        GroundTruth gt;
        rig->renderAt(0.0, left, right, &gt);
        std::vector<cv::Point2f> pts;
        for (const auto& f : s.features) pts.push_back(f.feature.left.pt);
        counts.add(eval::countFeatures(s, eval::Scorer::classesAt(gt, *rig->surfaces(), pts), [](const SnapshotFeature& f) { return f.label; }));
    }
    return counts;
}

eval::FeatureCounts scoreInProcess(const hw::SessionOutcome& run) {
    eval::FeatureCounts counts;
    for (size_t i = 0; i < run.truth.size() && i < run.snapshots.size(); ++i)
        counts.add(eval::countFeatures(run.snapshots[i], run.truth[i], [](const SnapshotFeature& f) { return f.label; }));
    return counts;
}

hw::SessionOutcome runSession(const hw::Settings& settings, hw::TeachingRequest request, db::ObjectDatabase& database) {
    hw::TeachingSession session(settings, request);
    return runCliSession(session, database);
}

// What one run of the experiment shares: its options, the executable, its folder, the faults.
struct LiveRun {
    const Args& args;
    hw::Settings& settings;
    std::string heft;
    fs::path dir;
    Faults faults;
};

// 1. Hand-eye, on a rig serving the board, the poses about the teaching path's centre.
nlohmann::json calibrateHandEyeLive(const LiveRun& run, const fs::path& handEyePath) {
    hw::sim::SimServeProcess rig(run.heft, run.dir / "serve-board", served(run.args, "board", run.faults));
    hw::HandEyePlan plan;
    plan.poses = run.args.getInt("poses", plan.poses, 3, 200);
    plan.settle_s = std::max(plan.settle_s, run.faults.latency_ms / 1000 + run.faults.clockOffset_s + 0.3);
    hw::SourceOptions camera;
    camera.calib = rig.calib;
    hw::HandEyeHooks hooks;
    hooks.progress = [](const std::string& l) { progress("live: " + l); };
    hooks.stopRequested = [] { return interrupted(); };
    hw::LiveHandEye he = hw::calibrateHandEyeAt(rig.arm, rig.camera, camera, run.settings, plan,
                                                hw::sim::loadScene(run.settings.sim).pathCentre, ChessboardSpec{}, HandEyeLimits{}, hooks);
    progressDone();
    if (!he.result.refused.empty()) throw Error("experiment live: the hand-eye calibration was refused: " + he.result.refused);
    saveHandEye(handEyeFileFor(he.result, he.calibration, he.arm, he.camera), handEyePath.string());
    auto truth = hw::sim::servedTruth(rig.truth);
    if (!truth) throw Error("experiment live: the served rig gave no truth at " + rig.truth);
    nlohmann::json j = {{"truth_error_mm", translationError_mm(he.result.baseFromCamera, truth->baseFromCamera)},
                        {"truth_error_deg", rotationError_deg(he.result.baseFromCamera, truth->baseFromCamera)},
                        {"residual_mm", he.result.residual_mm},
                        {"residual_deg", he.result.residual_deg},
                        {"poses_used", he.result.posesUsed},
                        {"poses_skipped", he.result.posesSkipped},
                        {"method", he.result.method}};
    std::printf("hand-eye: %.2f mm, %.3f deg from the truth (%d poses, %s)\n", j["truth_error_mm"].get<double>(),
                j["truth_error_deg"].get<double>(), he.result.posesUsed, he.result.method.c_str());
    return j;
}

// A live session on a served rig holding `object` (none: arm training), into `database`. With
// `graspYaw`, the served gripper holds the object at that wrist yaw and the session is resumed
// into the object taught before (an operator's regrasp, then `heft teach --resume`).
hw::SessionOutcome liveSession(const LiveRun& run, const std::string& motion, const std::string& object, const fs::path& handEyePath,
                               db::ObjectDatabase& database, const fs::path& truthLog, double* injected,
                               std::optional<double> graspYaw = std::nullopt) {
    auto options = served(run.args, object, run.faults);
    options.insert(options.end(), {"--set", "sim.motion=" + motion});
    if (graspYaw) options.insert(options.end(), {"--set", "sim.grasp_yaw_deg=" + std::to_string(*graspYaw)});
    if (!truthLog.empty()) options.insert(options.end(), {"--truth-log", truthLog.string()});
    hw::sim::SimServeProcess rig(run.heft, run.dir / ("serve-" + object + "-" + motion), options);
    if (injected) *injected = hw::sim::servedTruthOffset(rig.truth);
    hw::TeachingRequest r;
    r.kind = object == "none" ? SessionKind::ArmTraining : SessionKind::ObjectTeaching;
    if (object != "none") r.object = object;
    r.source = rig.camera;
    r.progressLabel = std::string(object == "none" ? "live train-arm " : "live teach ") + motion;
    r.live = {rig.camera, rig.calib, 0, rig.arm, handEyePath.string(), std::nullopt};
    if (graspYaw) r.resume = true, r.progressLabel += " grasp " + std::to_string(int(std::lround(*graspYaw)));
    return runSession(run.settings, r, database);
}

// 2. One motion: the arm trained and the cube taught live, then the same in-process; compared.
nlohmann::json compareLiveAndInProcess(const LiveRun& run, const std::string& motion, const fs::path& handEyePath) {
    hw::Settings& s = run.settings;  // one registry: the motion set for this round
    s.sim.motion = motion;
    const fs::path liveDb = run.dir / ("live-" + motion + ".db"), simDb = run.dir / ("in-process-" + motion + ".db");
    const fs::path truthLog = run.dir / ("truth-" + motion + ".csv");
    fs::remove(liveDb), fs::remove(simDb);
    hw::SessionOutcome live;
    double injected = 0;
    {
        db::ObjectDatabase database(liveDb.string(), db::ObjectDatabase::Access::ReadWrite);
        liveSession(run, motion, "none", handEyePath, database, {}, nullptr);
        live = liveSession(run, motion, "cube", handEyePath, database, truthLog, &injected);
    }
    hw::sim::SimParams servedCube = s.sim;
    servedCube.object = "cube";
    eval::FeatureCounts liveCounts =
        scoreLiveSnapshots(live.snapshots, live.cameraArmOffset_s.value_or(0), injected, readTruthLog(truthLog), servedCube);
    // In-process: the rig at its camera's rate, frame-exact, on the same seed.
    hw::SessionOutcome inProcess;
    {
        db::ObjectDatabase database(simDb.string(), db::ObjectDatabase::Access::ReadWrite);
        hw::BatchTeaching batch;
        batch.nativeRate = true, batch.scoreWithTruth = true, batch.database = &database;
        batch.armLabel = "in-process train-arm " + motion;
        batch.label = [&](size_t, size_t) { return "in-process teach " + motion; };
        hw::BatchHooks hooks;
        hooks.run = [&](hw::TeachingSession& session) { return runCliSession(session, database); };
        inProcess = std::move(hw::teachAll(s, batch, {{"cube", servedCube, {}}}, hooks).objects[0][0]);
    }
    eval::FeatureCounts simCounts = scoreInProcess(inProcess);
    std::printf("%s: live object precision %.3f over %zu snapshots (in-process %.3f over %zu); %lld of %lld frames processed; "
                "camera-arm offset %.3f s (injected %.3f s)\n",
                motion.c_str(), liveCounts.objectPrecision(), live.snapshots.size(), simCounts.objectPrecision(),
                inProcess.snapshots.size(), static_cast<long long>(live.frames - live.droppedFrames),
                static_cast<long long>(live.frames), live.cameraArmOffset_s.value_or(0), injected);
    return {{"motion", motion},
            {"object_precision", liveCounts.objectPrecision()},
            {"snapshots", live.snapshots.size()},
            {"object_precision_in_process", simCounts.objectPrecision()},
            {"snapshots_in_process", inProcess.snapshots.size()},
            {"frames", live.frames},
            {"processed", live.frames - live.droppedFrames},
            {"dropped", live.droppedFrames},
            {"estimated_offset_s", live.cameraArmOffset_s.value_or(0)},
            {"injected_offset_s", injected}};
}

// 3. The pick check: the object taught live placed among the clutter, recognised, the gripper
// sent to it.
nlohmann::json pickLive(const LiveRun& run, const std::vector<std::string>& motions, const fs::path& handEyePath, int placements) {
    PickCheck check;
    std::vector<double> graspsTaught = {0};
    check.placements = placements, check.seed = unsigned(run.settings.sim.seed);
    check.handEye = handEyePath.string();
    if (run.args.has("database")) {
        check.database = run.args.require("database");
        check.maxYaw_deg = run.args.getDouble("max-yaw", 180, 0, 180, "deg");
    } else {
        // The model with the most aspects (the last motion's) meets the placements' turns; one
        // that saw a single side meets only placements turned little from it.
        check.database = (run.dir / ("live-" + motions.back() + ".db")).string();
        if (motions.back() == "square") {
            check.maxYaw_deg = 35;
        } else {
            // The fingers hide the two faces they hold (hw/sim/sim_params.h): a cube turned on the
            // table shows them, so the object gets its second grasp first, taught live too.
            db::ObjectDatabase database(check.database, db::ObjectDatabase::Access::ReadWrite);
            liveSession(run, motions.back(), "cube", handEyePath, database, {}, nullptr, kSecondGraspYaw_deg);
            graspsTaught.push_back(kSecondGraspYaw_deg);
        }
    }
    hw::sim::SimServeProcess rig(run.heft, run.dir / "serve-pick", served(run.args, "none", run.faults));
    nlohmann::json p = runPickCheck(check, rig, run.settings);
    if (!run.args.has("database")) p["grasps_taught_deg"] = graspsTaught;
    std::printf("pick check: the gripper within 1 cm of the object at %d of %d placements (recognised at %d); base-frame pose "
                "error median %.1f mm, %.2f deg\n",
                p["within_1cm"].get<int>(), placements, p["recognised"].get<int>(),
                p["median_position_error_mm"].is_number() ? p["median_position_error_mm"].get<double>() : NAN,
                p["median_rotation_error_deg"].is_number() ? p["median_rotation_error_deg"].get<double>() : NAN);
    return p;
}

}  // namespace

int runLiveExperiment(const Args& args, hw::Settings& settings) {
    const std::string jsonPath = args.require("json");
    checkWritable(jsonPath);
    std::vector<std::string> motions;
    {
        std::stringstream ss(args.get("motions", "square,all-aspect"));
        for (std::string m; std::getline(ss, m, ',');)
            if (!m.empty()) motions.push_back(m);
    }
    for (const auto& m : motions) {
        hw::sim::SimParams p = settings.sim;
        p.motion = m;
        p.validate();  // an unknown motion is named before anything starts
    }
    if (motions.empty()) throw Error("--motions: name at least one (square, turn, all-aspect)");
    if (args.has("database") != args.has("hand-eye")) throw Error("--database and --hand-eye go together (the pick check on an earlier session)");
    const int placements = args.getInt("placements", 20, 0, 1000);
    LiveRun run{args, settings, selfExecutable(),
                args.has("out") ? fs::path(args.require("out")) : fs::temp_directory_path() / ("heft-experiment-live-" + std::to_string(::getpid())),
                Faults{}};
    fs::create_directories(run.dir);
    installInterruptHandler();
    nlohmann::json doc = {{"faults", {{"latency_ms", run.faults.latency_ms}, {"jitter_ms", run.faults.jitter_ms},
                                      {"drop", run.faults.drop}, {"clock_offset_s", run.faults.clockOffset_s}}}};
    // With --database (and --hand-eye) only the pick check runs, on what was taught before.
    const fs::path handEyePath = args.has("hand-eye") ? fs::path(args.require("hand-eye")) : run.dir / "hand_eye.yml";
    if (!args.has("database")) {
        doc["hand_eye"] = calibrateHandEyeLive(run, handEyePath);
        nlohmann::json sessions = nlohmann::json::array();
        for (const std::string& motion : motions) sessions.push_back(compareLiveAndInProcess(run, motion, handEyePath));
        doc["sessions"] = sessions;
    }
    if (placements > 0) doc["pick"] = pickLive(run, motions, handEyePath, placements);
    doc["out"] = run.dir.string();
    writeJson(doc, jsonPath);
    return 0;
}

}  // namespace heft::app
