// train-arm and teach: real teaching sessions on the simulated rig or a recording of one, stored snapshot by snapshot
// in the object database (one transaction each: a killed session keeps what it committed). The session itself is
// hw/session/teaching_session.h, the same one the window runs.
#include "app/arm_motion.h"
#include "app/cli_session.h"
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/grasps.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/object_model.h"
#include "hw/session/next_grasp.h"

#include <cstdio>
#include <map>

namespace heft::app {

namespace {

void printCounts(const char* what, const eval::FeatureCounts& c) {
    std::printf("  %s: true arm %.0f, true object %.0f, false arm %.0f, false object %.0f "
                "(object precision %.3f, arm precision %.3f)\n",
                what, c.true_arm, c.true_object, c.false_arm, c.false_object, c.objectPrecision(), c.armPrecision());
}

void printRecorded(const hw::TeachingRequest& req, const hw::SessionOutcome& run) {
    if (!req.recordDir.empty())
        std::printf("  recorded %lld processed frames into %s (replay: --source recording:%s)\n", static_cast<long long>(run.framesRecorded),
                    req.recordDir.c_str(), req.recordDir.c_str());
}

// The options train-arm and teach share: --source, --snapshots, --native-rate.
hw::TeachingRequest requestFrom(const Args& args, SessionKind kind) {
    hw::TeachingRequest req;
    req.kind = kind;
    req.source = args.get("source", "sim");
    req.maxSnapshots = args.getInt("snapshots", 0);
    req.nativeRate = req.realTime = args.has("native-rate");
    // A live camera: its calibration, the arm that moves the object and the hand-eye file.
    req.live.calib = args.get("calib", "");
    req.live.cameraFps = args.getDouble("camera-fps", 0, 0, 1000, "Hz");
    req.live.arm = args.get("arm", "");
    req.live.handEye = args.get("hand-eye", "");
    if (args.has("centre")) req.live.centre = parsePoint(args.require("centre"), "--centre");
    req.recordDir = args.get("record", "");
    if (!hw::isLiveCamera(req.source))
        for (const char* o : {"arm", "hand-eye", "centre"})
            if (args.has(o)) throw Error(std::string("--") + o + " goes with a live camera (--source uvc:... or stream:...); --source " + req.source + " has its arm's states");
    return req;
}

}  // namespace

int runTrainArm(int argc, char** argv) {
    Args args = argsFor("train-arm", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    hw::TeachingRequest req = requestFrom(args, SessionKind::ArmTraining);
    req.progressLabel = "train-arm";
    hw::TeachingSession session(settings, req);  // the source is checked before the database is touched
    std::string path = args.require("db");
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite, args.getInt("busy-timeout-ms", 5000));
    installInterruptHandler();
    hw::SessionOutcome run = runCliSession(session, database);
    std::printf("arm training: %lld frames at %.2f Hz (%lld processed, %lld dropped), ArmSpeed %.3f m/s, %zu snapshots, %d arm features -> %s\n"
                "  %.1f s (%.0f ms per frame: SIFT %.0f, matching %.1f, tracking %.1f)\n",
                static_cast<long long>(run.frames), run.frameRate_hz, static_cast<long long>(run.frames - run.droppedFrames),
                static_cast<long long>(run.droppedFrames), run.armSpeed_mps, run.snapshots.size(),
                run.armFeatures, path.c_str(), run.seconds, run.meanTimings.total_ms, run.meanTimings.sift_ms,
                run.meanTimings.match_ms, run.meanTimings.track_ms);
    printRecorded(req, run);
    return 0;
}

namespace {

// One teaching session: its summary printed; after a resumed one (a later grasp), whether the
// object's model took it in.
void teachOnce(const hw::Settings& settings, const hw::TeachingRequest& req, const Args& args) {
    hw::TeachingSession session(settings, req);
    std::string path = args.require("db");
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite, args.getInt("busy-timeout-ms", 5000));
    hw::SessionOutcome run = runCliSession(session, database);

    eval::FeatureCounts counts;
    for (size_t i = 0; i < run.truth.size() && i < run.snapshots.size(); ++i)
        counts.add(eval::countFeatures(run.snapshots[i], run.truth[i], [](const SnapshotFeature& f) { return f.label; }));
    size_t objectFeatures = 0;
    for (const auto& s : run.snapshots) objectFeatures += s.count(FeatureLabel::Object);
    if (run.refinement)
        std::printf("refinement across %zu objects: %zu snapshot pairs compared, %zu object features marked arm\n",
                    run.objectsInDatabase, run.refinement->compared, run.refinement->marked);
    std::printf("taught '%s': %lld frames at %.2f Hz (%lld processed, %lld dropped), %zu snapshots, %zu object features -> %s (%zu objects)\n"
                "  %.1f s (%.0f ms per frame: SIFT %.0f, matching %.1f, tracking %.1f, snapshots %.1f)\n",
                req.object.c_str(), static_cast<long long>(run.frames), run.frameRate_hz,
                static_cast<long long>(run.frames - run.droppedFrames), static_cast<long long>(run.droppedFrames), run.snapshots.size(),
                objectFeatures, path.c_str(), run.objectsInDatabase, run.seconds, run.meanTimings.total_ms,
                run.meanTimings.sift_ms, run.meanTimings.match_ms, run.meanTimings.track_ms, run.meanTimings.snapshot_ms);
    printRecorded(req, run);
    if (run.truth.size() == run.snapshots.size() && !run.snapshots.empty())
        printCounts("against the simulator's ground truth", counts);
    if (req.resume) {
        // Each session is one grasp: say whether this one joined the object's model, and why not.
        if (std::string note = hw::graspsNote(database, req.object, settings.recog); !note.empty())
            std::printf("  its model: %s\n", note.c_str());
    }
}

}  // namespace

int runTeach(int argc, char** argv) {
    Args args = argsFor("teach", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    hw::TeachingRequest req = requestFrom(args, SessionKind::ObjectTeaching);
    req.object = args.require("object");
    if (req.object.empty()) throw Error("--object needs a name");
    req.replace = args.has("replace");
    req.resume = args.has("resume");
    req.scoreWithTruth = true;  // the simulator knows; the summary says how well it went
    req.progressLabel = "teach " + req.object;
    installInterruptHandler();
    if (!args.has("grasps")) {
        teachOnce(settings, req, args);
        return 0;
    }
    // --grasps: the simulated rig sets the object down and grips it again for each grasp, one
    // session each, the later ones resumed into the first (as `--resume --set sim.grasp_yaw_deg=`
    // one by one). Every grasp is checked before the first moves.
    if (req.source != "sim") throw Error("--grasps: only the simulated rig regrasps by itself (--source sim); a real arm's operator regrasps and teaches with --resume");
    const std::vector<Grasp> grasps = graspsFrom(args.require("grasps"), settings.sim);
    for (size_t g = 0; g < grasps.size(); ++g) {
        settings.sim.grasp_yaw_deg = grasps[g].yaw, settings.sim.grasp_pitch_deg = grasps[g].pitch;
        hw::TeachingRequest r = req;
        if (g > 0) r.replace = false, r.resume = true;
        r.progressLabel = req.progressLabel + " grasp " + grasps[g].text();
        std::printf("grasp %zu of %zu, %s:\n", g + 1, grasps.size(), grasps[g].text().c_str());
        teachOnce(settings, r, args);
    }
    return 0;
}

}  // namespace heft::app
