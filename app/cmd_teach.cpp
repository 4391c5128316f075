// train-arm and teach: real teaching sessions on the simulated rig or a recording of one, stored snapshot by snapshot
// in the object database (one transaction each: a killed session keeps what it committed).
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "app/teach_session.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/teach/refiner.h"
#include "hw/recording.h"

#include <cstdio>
#include <iostream>

namespace heft::app {

namespace {

// Teaching needs the arm's states with each frame: the simulated rig, or a recording of a session.
std::string sessionSource(const Args& args) {
    std::string source = args.get("source", "sim");
    if (source != "sim" && source.rfind("recording:", 0) != 0)
        throw Error("--source " + source +
                    ": a teaching session needs the arm's states with its frames: 'sim' or 'recording:DIR' "
                    "(a live arm and camera record first with `heft record`)");
    if (source == "recording:") throw Error("--source recording: needs a folder (recording:DIR)");
    if (source != "sim") hw::RecordingSource check(source.substr(10));  // a bad folder fails before the database is touched
    return source;
}

SessionOutcome runSession(const hw::Settings& settings, const SessionRequest& req, const std::string& source) {
    if (source == "sim") return runSimSession(settings, req);
    return runRecordingSession(settings, req, source.substr(std::string("recording:").size()));
}

std::set<std::string> teachOptions(std::set<std::string> more) {
    more.insert({"source", "db", "snapshots", "busy-timeout-ms"});
    return pipelineOptions(std::move(more));
}

void printCounts(const char* what, const eval::FeatureCounts& c) {
    std::printf("  %s: true arm %.0f, true object %.0f, false arm %.0f, false object %.0f "
                "(object precision %.3f, arm precision %.3f)\n",
                what, c.true_arm, c.true_object, c.false_arm, c.false_object, c.objectPrecision(), c.armPrecision());
}

std::string sourceOf(const hw::Settings& settings, const std::string& source) {
    if (source != "sim") return source;
    return "sim (seed " + std::to_string(settings.sim.seed) + ", object " + settings.sim.object + " #" +
           std::to_string(settings.sim.object_index) +
           (settings.sim.textures.empty() ? std::string() : ", textures " + settings.sim.textures) + ")";
}

}  // namespace

int runTrainArm(int argc, char** argv) {
    Args args(argc, argv, 1, teachOptions({}), {"native-rate"});
    std::string source = sessionSource(args);
    hw::Settings settings;
    applySettings(settings, args);
    std::string path = args.require("db");
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite, args.getInt("busy-timeout-ms", 5000));
    installInterruptHandler();

    SessionRequest req;
    req.kind = SessionKind::ArmTraining;
    req.sim = settings.sim;
    req.sim.object = "none";
    req.sim.distractor = false;
    req.maxSnapshots = args.getInt("snapshots", 0);
    req.nativeRate = args.has("native-rate");
    req.progressLabel = "train-arm";
    int64_t session = database.beginSession(db::SessionKind::ArmTraining, "", sourceOf(settings, source),
                                            jsonText(settingsJson(settings), -1));
    req.onSnapshot = [&](const Snapshot& s) { database.addSnapshot(session, s); };
    SessionOutcome run = runSession(settings, req, source);

    ArmFeatures arm = armFeaturesFrom(run.snapshots, run.source);
    if (arm.descriptors.empty())
        throw Error("the training session found no moving arm features; the arm database is unchanged");
    database.endSession(session, run.frames, run.frameRate_hz, false);
    std::printf("arm training: %lld frames at %.2f Hz, ArmSpeed %.3f m/s, %zu snapshots, %d arm features -> %s\n"
                "  %.1f s (%.0f ms per frame: SIFT %.0f, matching %.1f, tracking %.1f)\n",
                static_cast<long long>(run.frames), run.frameRate_hz, run.armSpeed_mps, run.snapshots.size(),
                arm.descriptors.rows, path.c_str(), run.seconds, run.meanTimings.total_ms, run.meanTimings.sift_ms,
                run.meanTimings.match_ms, run.meanTimings.track_ms);
    return 0;
}

int runTeach(int argc, char** argv) {
    Args args(argc, argv, 1, teachOptions({"object"}), {"replace", "native-rate"});
    std::string source = sessionSource(args);
    hw::Settings settings;
    applySettings(settings, args);
    std::string path = args.require("db");
    std::string name = args.require("object");
    if (name.empty()) throw Error("--object needs a name");
    if (source == "sim" && settings.sim.object == "none") throw Error("sim.object is none: the gripper must hold an object to teach it");
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite, args.getInt("busy-timeout-ms", 5000));
    std::optional<ArmFeatures> armFeatures = database.armFeatures();
    if (!armFeatures) throw Error(path + " holds no arm feature database: run `heft train-arm --db " + path + "` first");
    if (database.taught(name) && !args.has("replace"))
        throw Error(path + " already holds an object named '" + name + "' (--replace re-teaches it)");
    auto arm = std::make_shared<const ArmDatabase>(*armFeatures, settings.arm);
    installInterruptHandler();

    SessionRequest req;
    req.kind = SessionKind::ObjectTeaching;
    req.sim = settings.sim;
    req.arm = arm;
    req.maxSnapshots = args.getInt("snapshots", 0);
    req.nativeRate = args.has("native-rate");
    req.scoreWithTruth = true;  // the simulator knows; the summary says how well it went
    req.progressLabel = "teach " + name;
    int64_t session = database.beginSession(db::SessionKind::ObjectTeaching, name, sourceOf(settings, source),
                                            jsonText(settingsJson(settings), -1));
    req.onSnapshot = [&](const Snapshot& s) { database.addSnapshot(session, s); };
    SessionOutcome run = runSession(settings, req, source);

    eval::FeatureCounts counts;
    for (size_t i = 0; i < run.truth.size() && i < run.snapshots.size(); ++i)
        counts.add(eval::countFeatures(run.snapshots[i], run.truth[i], [](const SnapshotFeature& f) { return f.label; }));
    size_t objectFeatures = 0;
    for (const auto& s : run.snapshots) objectFeatures += s.count(FeatureLabel::Object);
    // The new session replaces the object's earlier ones (--replace, or sessions interrupted).
    database.endSession(session, run.frames, run.frameRate_hz, true);
    size_t objects = database.objects().size();
    if (settings.refine.enabled && objects > 1) {
        // Cross-object refinement over everything the database holds, this object included.
        std::vector<TaughtObject> all = database.taughtObjects();
        RefineReport report = refineAcrossObjects(all, settings.refine);
        database.updateLabels(all);
        std::printf("refinement across %zu objects: %zu snapshot pairs compared, %zu object features marked arm\n",
                    all.size(), report.compared, report.marked);
    }
    std::printf("taught '%s': %lld frames at %.2f Hz, %zu snapshots, %zu object features -> %s (%zu objects)\n"
                "  %.1f s (%.0f ms per frame: SIFT %.0f, matching %.1f, tracking %.1f, snapshots %.1f)\n",
                name.c_str(), static_cast<long long>(run.frames), run.frameRate_hz, run.snapshots.size(),
                objectFeatures, path.c_str(), objects, run.seconds, run.meanTimings.total_ms, run.meanTimings.sift_ms,
                run.meanTimings.match_ms, run.meanTimings.track_ms, run.meanTimings.snapshot_ms);
    if (run.truth.size() == run.snapshots.size() && !run.snapshots.empty())
        printCounts("against the simulator's ground truth", counts);
    return 0;
}

}  // namespace heft::app
