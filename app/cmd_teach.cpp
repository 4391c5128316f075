// train-arm and teach: real teaching sessions on the simulated rig, stored in a feature database.
#include "app/commands.h"
#include "app/common.h"
#include "app/teach_session.h"
#include "core/error.h"
#include "core/teach/feature_store.h"
#include "core/teach/refiner.h"

#include <cstdio>
#include <iostream>

namespace heft::app {

namespace {

void requireSimSource(const Args& args) {
    std::string source = args.get("source", "sim");
    if (source != "sim")
        throw Error("--source " + source + ": only the simulated rig ('sim') can run a teaching session so far");
}

std::set<std::string> teachOptions(std::set<std::string> more) {
    more.insert({"source", "db", "snapshots"});
    return pipelineOptions(std::move(more));
}

void printCounts(const char* what, const eval::FeatureCounts& c) {
    std::printf("  %s: true arm %.0f, true object %.0f, false arm %.0f, false object %.0f "
                "(object precision %.3f, arm precision %.3f)\n",
                what, c.true_arm, c.true_object, c.false_arm, c.false_object, c.objectPrecision(), c.armPrecision());
}

}  // namespace

int runTrainArm(int argc, char** argv) {
    Args args(argc, argv, 1, teachOptions({}), {"native-rate"});
    requireSimSource(args);
    hw::Settings settings;
    applySettings(settings, args);
    std::string db = args.require("db");
    FeatureStore store = FeatureStore::load(db);  // refuses a foreign file before the session runs
    installInterruptHandler();

    SessionRequest req;
    req.kind = SessionKind::ArmTraining;
    req.sim = settings.sim;
    req.sim.object = "none";
    req.sim.distractor = false;
    req.maxSnapshots = args.getInt("snapshots", 0);
    req.nativeRate = args.has("native-rate");
    req.progressLabel = "train-arm";
    SessionOutcome run = runSimSession(settings, req);

    store.arm = armFeaturesFrom(run.snapshots, run.source);
    if (store.arm->descriptors.empty())
        throw Error("the training session found no moving arm features; the database is unchanged");
    store.save(db);
    std::printf("arm training: %lld frames at %.2f Hz, ArmSpeed %.3f m/s, %zu snapshots, %d arm features -> %s\n"
                "  %.1f s (%.0f ms per frame: SIFT %.0f, matching %.1f, tracking %.1f)\n",
                static_cast<long long>(run.frames), run.frameRate_hz, run.armSpeed_mps, run.snapshots.size(),
                store.arm->descriptors.rows, db.c_str(), run.seconds, run.meanTimings.total_ms,
                run.meanTimings.sift_ms, run.meanTimings.match_ms, run.meanTimings.track_ms);
    return 0;
}

int runTeach(int argc, char** argv) {
    Args args(argc, argv, 1, teachOptions({"object"}), {"replace", "native-rate"});
    requireSimSource(args);
    hw::Settings settings;
    applySettings(settings, args);
    std::string db = args.require("db");
    std::string name = args.require("object");
    if (name.empty()) throw Error("--object needs a name");
    FeatureStore store = FeatureStore::load(db);
    if (!store.arm) throw Error(db + " holds no arm feature database: run `heft train-arm --db " + db + "` first");
    if (store.object(name) && !args.has("replace"))
        throw Error(db + " already holds an object named '" + name + "' (--replace re-teaches it)");
    auto arm = std::make_shared<const ArmDatabase>(*store.arm, settings.arm);
    installInterruptHandler();

    SessionRequest req;
    req.kind = SessionKind::ObjectTeaching;
    req.sim = settings.sim;
    if (req.sim.object == "none") throw Error("sim.object is none: the gripper must hold an object to teach it");
    req.arm = arm;
    req.maxSnapshots = args.getInt("snapshots", 0);
    req.nativeRate = args.has("native-rate");
    req.scoreWithTruth = true;  // the simulator knows; the summary says how well it went
    req.progressLabel = "teach " + name;
    SessionOutcome run = runSimSession(settings, req);

    eval::FeatureCounts counts;
    for (size_t i = 0; i < run.snapshots.size(); ++i)
        counts.add(eval::countFeatures(run.snapshots[i], run.truth[i], [](const SnapshotFeature& f) { return f.label; }));
    TaughtObject object{name, std::move(run.snapshots)};
    size_t objectFeatures = 0;
    for (const auto& s : object.snapshots) objectFeatures += s.count(FeatureLabel::Object);
    if (TaughtObject* old = store.object(name)) *old = std::move(object);
    else store.objects.push_back(std::move(object));
    if (settings.refine.enabled && store.objects.size() > 1) {
        // Cross-object refinement over everything the database holds, this object included.
        RefineReport report = refineAcrossObjects(store.objects, settings.refine);
        std::printf("refinement across %zu objects: %zu snapshot pairs compared, %zu object features marked arm\n",
                    store.objects.size(), report.compared, report.marked);
    }
    store.save(db);
    std::printf("taught '%s': %lld frames at %.2f Hz, %zu snapshots, %zu object features -> %s (%zu objects)\n"
                "  %.1f s (%.0f ms per frame: SIFT %.0f, matching %.1f, tracking %.1f, snapshots %.1f)\n",
                name.c_str(), static_cast<long long>(run.frames), run.frameRate_hz, store.object(name)->snapshots.size(),
                objectFeatures, db.c_str(), store.objects.size(), run.seconds, run.meanTimings.total_ms,
                run.meanTimings.sift_ms, run.meanTimings.match_ms, run.meanTimings.track_ms,
                run.meanTimings.snapshot_ms);
    printCounts("against the simulator's ground truth", counts);
    return 0;
}

}  // namespace heft::app
