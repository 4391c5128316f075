#include "hw/experiments/live_experiment.h"

#include "core/calib/hand_eye_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/eval/feature_counts.h"
#include "core/eval/scorer.h"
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

namespace heft::hw::experiments {

namespace fs = std::filesystem;

namespace {

constexpr double kSecondGraspYaw_deg = 90;  // the pick check's second grasp: the faces the first one's fingers hid

// The served rig's options: the experiment's own --set assignments (seed, path, ...) and the
// object it serves.
std::vector<std::string> served(const LiveOptions& options, const std::string& object) {
    std::vector<std::string> o = options.faults.options();
    for (const auto& a : options.servedAssignments) o.insert(o.end(), {"--set", a});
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
                                       const std::vector<TruePose>& truth, const sim::SimParams& servedRig) {
    auto rig = sim::makeSimRig(servedRig);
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

eval::FeatureCounts scoreInProcess(const SessionOutcome& run) {
    eval::FeatureCounts counts;
    for (size_t i = 0; i < run.truth.size() && i < run.snapshots.size(); ++i)
        counts.add(eval::countFeatures(run.snapshots[i], run.truth[i], [](const SnapshotFeature& f) { return f.label; }));
    return counts;
}

// What one run of the experiment shares: its options, the executable, its folder, the faults.
struct LiveRun {
    const LiveOptions& options;
    Settings& settings;
    fs::path dir;
    ExperimentProgress& progress;
};

// 1. Hand-eye, on a rig serving the board, the poses about the teaching path's centre.
HandEyeFigures calibrateHandEyeLive(const LiveRun& run, const fs::path& handEyePath) {
    sim::SimServeProcess rig(run.options.heft, run.dir / "serve-board", served(run.options, "board"));
    HandEyePlan plan;
    if (run.options.poses > 0) plan.poses = run.options.poses;
    plan.settle_s = std::max(plan.settle_s, run.options.faults.latency_ms / 1000 + run.options.faults.clockOffset_s + 0.3);
    SourceOptions camera;
    camera.calib = rig.calib;
    HandEyeHooks hooks;
    hooks.progress = [&](const std::string& l) { run.progress.line("live: " + l); };
    hooks.stopRequested = [&] { return run.progress.stopRequested(); };
    LiveHandEye he = calibrateHandEyeAt(rig.arm, rig.camera, camera, run.settings, plan,
                                                sim::loadScene(run.settings.sim).pathCentre, ChessboardSpec{}, HandEyeLimits{}, hooks);
    if (!he.result.refused.empty()) throw Error("experiment live: the hand-eye calibration was refused: " + he.result.refused);
    saveHandEye(handEyeFileFor(he.result, he.calibration, he.arm, he.camera), handEyePath.string());
    auto truth = sim::servedTruth(rig.truth);
    if (!truth) throw Error("experiment live: the served rig gave no truth at " + rig.truth);
    HandEyeFigures f{translationError_mm(he.result.baseFromCamera, truth->baseFromCamera),
                     rotationError_deg(he.result.baseFromCamera, truth->baseFromCamera),
                     he.result.residual_mm, he.result.residual_deg, he.result.posesUsed, he.result.posesSkipped, he.result.method};
    char line[200];
    std::snprintf(line, sizeof line, "hand-eye: %.2f mm, %.3f deg from the truth (%d poses, %s)", f.truthError_mm, f.truthError_deg,
                  f.posesUsed, f.method.c_str());
    run.progress.report(line);
    return f;
}

// A live session on a served rig holding `object` (none: arm training), into `database`. With
// `graspYaw`, the served gripper holds the object at that wrist yaw and the session is resumed
// into the object taught before (an operator's regrasp, then `heft teach --resume`).
SessionOutcome liveSession(const LiveRun& run, const std::string& motion, const std::string& object, const fs::path& handEyePath,
                               db::ObjectDatabase& database, const fs::path& truthLog, double* injected,
                               std::optional<double> graspYaw = std::nullopt) {
    auto options = served(run.options, object);
    options.insert(options.end(), {"--set", "sim.motion=" + motion});
    if (graspYaw) options.insert(options.end(), {"--set", "sim.grasp_yaw_deg=" + std::to_string(*graspYaw)});
    if (!truthLog.empty()) options.insert(options.end(), {"--truth-log", truthLog.string()});
    sim::SimServeProcess rig(run.options.heft, run.dir / ("serve-" + object + "-" + motion), options);
    if (injected) *injected = sim::servedTruthOffset(rig.truth);
    TeachingRequest r;
    r.kind = object == "none" ? SessionKind::ArmTraining : SessionKind::ObjectTeaching;
    if (object != "none") r.object = object;
    r.source = rig.camera;
    r.progressLabel = std::string(object == "none" ? "live train-arm " : "live teach ") + motion;
    r.live = {rig.camera, rig.calib, 0, rig.arm, handEyePath.string(), std::nullopt};
    if (graspYaw) r.resume = true, r.progressLabel += " grasp " + std::to_string(int(std::lround(*graspYaw)));
    TeachingSession session(run.settings, r);
    return run.progress.runInto(session, database);
}

// 2. One motion: the arm trained and the cube taught live, then the same in-process; compared.
LiveSessionComparison compareLiveAndInProcess(const LiveRun& run, const std::string& motion, const fs::path& handEyePath) {
    Settings& s = run.settings;  // one registry: the motion set for this round
    s.sim.motion = motion;
    const fs::path liveDb = run.dir / ("live-" + motion + ".db"), simDb = run.dir / ("in-process-" + motion + ".db");
    const fs::path truthLog = run.dir / ("truth-" + motion + ".csv");
    fs::remove(liveDb), fs::remove(simDb);
    SessionOutcome live;
    double injected = 0;
    {
        db::ObjectDatabase database(liveDb.string(), db::ObjectDatabase::Access::ReadWrite);
        liveSession(run, motion, "none", handEyePath, database, {}, nullptr);
        live = liveSession(run, motion, "cube", handEyePath, database, truthLog, &injected);
    }
    sim::SimParams servedCube = s.sim;
    servedCube.object = "cube";
    eval::FeatureCounts liveCounts =
        scoreLiveSnapshots(live.snapshots, live.cameraArmOffset_s.value_or(0), injected, readTruthLog(truthLog), servedCube);
    // In-process: the rig at its camera's rate, frame-exact, on the same seed.
    SessionOutcome inProcess;
    {
        db::ObjectDatabase database(simDb.string(), db::ObjectDatabase::Access::ReadWrite);
        BatchTeaching batch;
        batch.nativeRate = true, batch.scoreWithTruth = true, batch.database = &database;
        batch.armLabel = "in-process train-arm " + motion;
        batch.label = [&](size_t, size_t) { return "in-process teach " + motion; };
        BatchHooks hooks;
        hooks.run = [&](TeachingSession& session) { return run.progress.runInto(session, database); };
        inProcess = std::move(teachAll(s, batch, {{"cube", servedCube, {}}}, hooks).objects[0][0]);
    }
    eval::FeatureCounts simCounts = scoreInProcess(inProcess);
    LiveSessionComparison c{motion, liveCounts.objectPrecision(), simCounts.objectPrecision(), live.snapshots.size(),
                            inProcess.snapshots.size(), live.frames, live.frames - live.droppedFrames, live.droppedFrames,
                            live.cameraArmOffset_s.value_or(0), injected};
    char line[300];
    std::snprintf(line, sizeof line, "%s: live object precision %.3f over %zu snapshots (in-process %.3f over %zu); %lld of %lld frames "
                  "processed; camera-arm offset %.3f s (injected %.3f s)", motion.c_str(), c.objectPrecision, c.snapshots,
                  c.objectPrecisionInProcess, c.snapshotsInProcess, static_cast<long long>(c.processed),
                  static_cast<long long>(c.frames), c.estimatedOffset_s, injected);
    run.progress.report(line);
    return c;
}

// 3. The pick check: the object taught live placed among the clutter, recognised, the gripper
// sent to it.
PickResult pickLive(const LiveRun& run, const fs::path& handEyePath) {
    const std::vector<std::string>& motions = run.options.motions;
    PickCheck check;
    std::vector<double> graspsTaught = {0};
    check.placements = run.options.placements, check.seed = unsigned(run.settings.sim.seed);
    check.handEye = handEyePath.string();
    if (!run.options.database.empty()) {
        check.database = run.options.database;
        check.maxYaw_deg = run.options.maxYaw_deg;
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
    sim::SimServeProcess rig(run.options.heft, run.dir / "serve-pick", served(run.options, "none"));
    PickResult p = runPickCheck(check, rig, run.settings, run.progress);
    if (run.options.database.empty()) p.graspsTaught_deg = graspsTaught;
    char line[300];
    std::snprintf(line, sizeof line, "pick check: the gripper within 1 cm of the object at %d of %d placements (recognised at %d); "
                  "base-frame pose error median %.1f mm, %.2f deg", p.within1cm, p.placements, p.recognised,
                  p.medianPositionError_mm, p.medianRotationError_deg);
    run.progress.report(line);
    return p;
}

}  // namespace

void LiveOptions::validate(const Settings& settings) const {
    for (const auto& m : motions) {
        sim::SimParams p = settings.sim;
        p.motion = m;
        p.validate();  // an unknown motion is named before anything starts
    }
    if (motions.empty()) throw Error("--motions: name at least one (square, turn, all-aspect)");
    if (database.empty() != handEye.empty()) throw Error("--database and --hand-eye go together (the pick check on an earlier session)");
    if (heft.empty()) throw Error("experiment live: no executable to serve the rigs");
}

std::vector<std::string> LiveFaults::options() const {
    auto text = [](double v) {
        std::ostringstream s;
        s << v;
        return s.str();
    };
    return {"--latency-ms", text(latency_ms), "--jitter-ms", text(jitter_ms), "--drop", text(drop), "--clock-offset-s",
            text(clockOffset_s)};
}

LiveResult runLiveExperiment(const LiveOptions& options, Settings& settings, const ExperimentHooks& hooks) {
    options.validate(settings);
    ExperimentProgress progress(hooks, "live", 0);
    LiveRun run{options, settings,
                options.outDir.empty() ? fs::temp_directory_path() / ("heft-experiment-live-" + std::to_string(::getpid())) : fs::path(options.outDir),
                progress};
    fs::create_directories(run.dir);
    LiveResult result;
    result.faults = options.faults;
    // With a database (and its hand-eye file) only the pick check runs, on what was taught before.
    const fs::path handEyePath = !options.handEye.empty() ? fs::path(options.handEye) : run.dir / "hand_eye.yml";
    if (options.database.empty()) {
        result.handEye = calibrateHandEyeLive(run, handEyePath);
        result.sessions.emplace();
        for (const std::string& motion : options.motions) result.sessions->push_back(compareLiveAndInProcess(run, motion, handEyePath));
    }
    if (options.placements > 0) result.pick = pickLive(run, handEyePath);
    result.out = run.dir.string();
    return result;
}

nlohmann::json toJson(const LiveResult& r) {
    nlohmann::json doc = {{"faults", {{"latency_ms", r.faults.latency_ms}, {"jitter_ms", r.faults.jitter_ms},
                                      {"drop", r.faults.drop}, {"clock_offset_s", r.faults.clockOffset_s}}}};
    if (r.handEye)
        doc["hand_eye"] = {{"truth_error_mm", r.handEye->truthError_mm}, {"truth_error_deg", r.handEye->truthError_deg},
                           {"residual_mm", r.handEye->residual_mm},      {"residual_deg", r.handEye->residual_deg},
                           {"poses_used", r.handEye->posesUsed},         {"poses_skipped", r.handEye->posesSkipped},
                           {"method", r.handEye->method}};
    if (r.sessions) {
        nlohmann::json sessions = nlohmann::json::array();
        for (const auto& c : *r.sessions)
            sessions.push_back({{"motion", c.motion},
                                {"object_precision", c.objectPrecision},
                                {"snapshots", c.snapshots},
                                {"object_precision_in_process", c.objectPrecisionInProcess},
                                {"snapshots_in_process", c.snapshotsInProcess},
                                {"frames", c.frames},
                                {"processed", c.processed},
                                {"dropped", c.dropped},
                                {"estimated_offset_s", c.estimatedOffset_s},
                                {"injected_offset_s", c.injectedOffset_s}});
        doc["sessions"] = sessions;
    }
    if (r.pick) doc["pick"] = toJson(*r.pick);
    doc["out"] = r.out;
    return doc;
}

}  // namespace heft::hw::experiments
