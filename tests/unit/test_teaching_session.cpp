// The one teaching session both front ends run (hw/session/teaching_session.h): its rules hold
// wherever it is started from.
#include "core/db/object_database.h"
#include "core/error.h"
#include "hw/session/next_grasp.h"
#include "hw/session/session_rig.h"
#include "hw/session/teaching_session.h"
#include "hw/sim/sim_rig.h"

#include "../support/scratch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <set>

using namespace heft;

namespace {

std::filesystem::path scratchDb(const std::string& name) {
    return test::ScratchFolders::instance().make("heft-session-", name) / "objects.heftdb";
}

hw::TeachingRequest armTraining(int snapshots) {
    hw::TeachingRequest r;
    r.kind = SessionKind::ArmTraining;
    r.maxSnapshots = snapshots;
    return r;
}

}  // namespace

TEST(TeachingSession, ArmTrainingShowsTheArmAloneWhateverTheSettingsSay) {
    hw::Settings settings;
    settings.registry().setAssignments({"sim.marker=true", "sim.distractor=true", "sim.object=can"});
    hw::TeachingSession session(settings, armTraining(1));
    EXPECT_EQ(session.simParams().object, "none");
    EXPECT_FALSE(session.simParams().marker);
    EXPECT_FALSE(session.simParams().distractor);
    EXPECT_NE(session.sourceDescription().find("object none"), std::string::npos) << session.sourceDescription();
}

// Issue 39: `heft record --arm-training` copied the rig rule and had drifted from it (the marker
// stayed). One definition now serves the session and the recorder.
TEST(TeachingSession, TheRigRuleIsOneDefinition) {
    hw::Settings settings;
    settings.sim.marker = true, settings.sim.distractor = true;
    const hw::sim::SimParams arm = hw::sessionRig(settings.sim, SessionKind::ArmTraining, true, settings.snapshot);
    EXPECT_EQ(arm.object, "none");
    EXPECT_FALSE(arm.distractor);
    EXPECT_FALSE(arm.marker);
    EXPECT_EQ(arm.frame_rate_hz, settings.sim.frame_rate_hz);  // at the camera's rate, its own
    const hw::sim::SimParams object = hw::sessionRig(settings.sim, SessionKind::ObjectTeaching, false, settings.snapshot);
    EXPECT_EQ(object.object, settings.sim.object);
    EXPECT_TRUE(object.marker);
    EXPECT_DOUBLE_EQ(object.frame_rate_hz, hw::sim::frameRateForSnapshots(settings.sim, hw::sim::kSnapshotsPerPath, 5));
    hw::sim::SimParams empty = settings.sim;
    empty.object = "none";
    EXPECT_THROW(hw::sessionRig(empty, SessionKind::ObjectTeaching, true, settings.snapshot), Error);
    hw::TeachingSession session(settings, armTraining(1));
    EXPECT_FALSE(session.simParams().marker);
}

TEST(TeachingSession, BadRequestsAreRefusedBeforeAnythingIsWritten) {
    hw::Settings settings;
    auto db = scratchDb("refused");
    EXPECT_THROW(hw::TeachingSession(settings, [] { auto r = armTraining(1); r.source = "firewire"; return r; }()), Error);
    EXPECT_THROW(hw::TeachingSession(settings, [] { auto r = armTraining(1); r.source = "recording:"; return r; }()), Error);
    EXPECT_THROW(hw::TeachingSession(settings, [] { auto r = armTraining(1); r.source = "recording:/no/such"; return r; }()),
                 Error);
    EXPECT_THROW(hw::TeachingSession(settings, [] { auto r = armTraining(-1); return r; }()), Error);
    hw::TeachingRequest teach;
    teach.object = "cube";
    settings.sim.object = "none";
    EXPECT_THROW(hw::TeachingSession(settings, teach), Error);  // nothing in the gripper
    settings.sim.object = "cube";
    settings.sim.width = 5;  // changed behind the registry's back: still refused
    EXPECT_THROW(hw::TeachingSession(settings, teach), Error);
    settings.sim.width = 640;
    // An object session into a database without an arm feature database stores nothing.
    db::ObjectDatabase database(db.string(), db::ObjectDatabase::Access::ReadWrite);
    hw::TeachingSession session(settings, teach);
    EXPECT_THROW(session.runInto(database), Error);
    EXPECT_TRUE(database.sessions(false).empty());
}

TEST(TeachingSession, StoresItsRealParametersAndEndsComplete) {
    hw::Settings settings;
    settings.registry().set("stereo.mode", "improved");
    auto path = scratchDb("stored");
    db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
    hw::TeachingSession session(settings, armTraining(2));
    hw::SessionOutcome run = session.runInto(database);
    EXPECT_EQ(run.snapshots.size(), 2u);
    EXPECT_GT(run.armFeatures, 0);
    auto sessions = database.sessions(true);
    ASSERT_EQ(sessions.size(), 1u);
    EXPECT_TRUE(sessions[0].complete());
    EXPECT_EQ(sessions[0].parameters, settings.json());
    EXPECT_NE(sessions[0].parameters.find("\"stereo.mode\":\"improved\""), std::string::npos);
    EXPECT_EQ(sessions[0].snapshots.size(), 2u);
    EXPECT_TRUE(database.armFeatures().has_value());
    EXPECT_THROW(session.run(), Error);  // one run per session
}

// A session on a rig the request names (the window's next grasp, an experiment's object) records
// that rig, so that --params from it runs the same one; and the next grasp is read from them.
TEST(TeachingSession, StoresTheRigItRanAndTheNextGraspIsTheFirstNotTaught) {
    hw::Settings settings;
    auto path = scratchDb("grasps");
    db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
    hw::TeachingSession arm(settings, armTraining(1));
    arm.runInto(database);
    auto next = [&](const hw::sim::SimParams& sim, const std::string& object) {
        auto g = hw::nextAllSidesGrasp(sim, database, object);
        return g ? std::to_string(int(g->yaw_deg)) + "/" + std::to_string(int(g->pitch_deg)) : std::string("none");
    };
    EXPECT_EQ(next(settings.sim, "cube"), "0/0");
    bool first = true;
    auto teach = [&](double yaw, double pitch) {
        hw::TeachingRequest r;
        r.object = "cube", r.maxSnapshots = 1, r.resume = !first;
        first = false;
        r.sim = settings.sim;
        r.sim->grasp_yaw_deg = yaw, r.sim->grasp_pitch_deg = pitch;
        hw::TeachingSession session(settings, r);
        session.runInto(database);
    };
    teach(0, 0);
    auto sessions = database.sessions(false);
    ASSERT_EQ(sessions.size(), 2u);
    EXPECT_EQ(sessions[1].parameters, settings.json()) << "the rig the settings hold: the same record";
    EXPECT_EQ(next(settings.sim, "cube"), "90/0");
    teach(90, 0);
    sessions = database.sessions(false);
    EXPECT_NE(sessions.back().parameters.find("\"sim.grasp_yaw_deg\":\"90\""), std::string::npos) << sessions.back().parameters;
    EXPECT_EQ(settings.sim.grasp_yaw_deg, 0.0) << "the settings themselves are untouched";
    teach(180, 90);  // tipped on its side the other way: not one of the grasps
    EXPECT_EQ(next(settings.sim, "cube"), "180/0");
    teach(-180, 0);  // the same grasp as 180
    EXPECT_EQ(next(settings.sim, "cube"), "-90/0");
    teach(-90, 0);
    EXPECT_EQ(next(settings.sim, "cube"), "0/90") << "the level grasps are taught: the cube tipped on its side shows its top";
    hw::sim::SimParams can = settings.sim;
    can.object = "can";
    EXPECT_EQ(next(can, "cube"), "none") << "a can is held upright only";
    teach(0, 90);
    EXPECT_EQ(next(settings.sim, "cube"), "none") << "every side's grasp is taught";
    EXPECT_EQ(next(settings.sim, "another"), "0/0");
    hw::sim::SimParams chosen = settings.sim;
    chosen.grasp_pitch_deg = 90;  // the operator's grasp stands
    EXPECT_EQ(next(chosen, "another"), "none");
}

TEST(TeachingSession, AStopKeepsWhatWasStoredAndMarksTheSessionIncomplete) {
    hw::Settings settings;
    auto path = scratchDb("stopped");
    db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
    hw::TeachingSession session(settings, armTraining(0));
    std::atomic<int> frames{0};
    hw::SessionHooks hooks;
    hooks.onFrame = [&](const hw::SessionFrame& f) {
        ++frames;
        EXPECT_NE(f.rig, nullptr);
        EXPECT_FALSE(f.frame.left.empty());
    };
    hooks.stopRequested = [&] { return frames >= 12; };
    EXPECT_THROW(session.runInto(database, hooks), hw::SessionStopped);
    auto sessions = database.sessions(true);
    ASSERT_EQ(sessions.size(), 1u);
    EXPECT_FALSE(sessions[0].complete());
    EXPECT_GE(sessions[0].snapshots.size(), 1u);  // a snapshot every 5 frames: stored as taken
    EXPECT_FALSE(database.armFeatures().has_value());  // an interrupted training is not the arm database
    EXPECT_TRUE(database.check().empty());
}

// Issue 40: one more snapshot was stored after the operator's stop (6 -> 7): the frames the engine
// still had queued were recorded. What it finishes after a stop is asked for is not stored.
TEST(TeachingSession, NothingIsStoredAfterTheStopIsAskedFor) {
    hw::Settings settings;
    settings.snapshot.interval_frames = 1;  // a snapshot at every frame that moved: each queued frame would add one
    auto path = scratchDb("nothing-after-stop");
    db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
    hw::TeachingSession session(settings, armTraining(0));
    std::atomic<bool> stop{false};
    std::atomic<size_t> storedAtStop{0};
    hw::SessionHooks hooks;
    hooks.onFrame = [&](const hw::SessionFrame& f) {
        if (!stop && f.snapshots >= 3) storedAtStop = f.snapshots, stop = true;  // the click, as that snapshot is stored
    };
    hooks.stopRequested = [&] { return bool(stop); };
    EXPECT_THROW(session.runInto(database, hooks), hw::SessionStopped);
    auto sessions = database.sessions(true);
    ASSERT_EQ(sessions.size(), 1u);
    EXPECT_EQ(sessions[0].snapshots.size(), storedAtStop.load());
}

// Issue 40: an object resumed three times held 26 snapshots, all from the first part of the square:
// each resume ran the motion from its start. A session stopped at half the square and resumed
// goes on from where it stopped, numbering on, and the object ends complete with the snapshots of
// the whole square: the same places as a session never stopped.
TEST(TeachingSession, AResumedSessionGoesOnWhereTheStoppedOneLeftOff) {
    hw::Settings settings;
    auto path = scratchDb("resume-half");
    db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
    hw::TeachingSession(settings, armTraining(2)).runInto(database);
    auto teach = [&](const std::string& object, bool resume, size_t stopAt) {
        hw::TeachingRequest r;
        r.object = object, r.resume = resume;
        hw::TeachingSession session(settings, r);
        std::atomic<bool> stop{false};
        hw::SessionHooks hooks;
        hooks.onFrame = [&](const hw::SessionFrame& f) {
            if (stopAt && f.snapshots >= stopAt) stop = true;
        };
        hooks.stopRequested = [&] { return bool(stop); };
        std::string said;
        hooks.note = [&](const std::string& line) { said += line; };
        if (stopAt) EXPECT_THROW(session.runInto(database, hooks), hw::SessionStopped);
        else session.runInto(database, hooks);
        return std::pair{said, session.resumedFrom()};
    };
    teach("whole", false, 0);  // never stopped: where each snapshot should be
    teach("cube", false, 9);   // half the square's 18
    auto [said, from] = teach("cube", true, 0);
    ASSERT_TRUE(from);
    EXPECT_NE(said.find("goes on along the square from"), std::string::npos) << said;
    const double side = hw::sim::loadScene(settings.sim).pathSide;
    EXPECT_NEAR(from->distance_m / (4 * side), 0.5, 0.06) << said;
    EXPECT_EQ(from->nextSnapshot, 9);
    EXPECT_EQ(from->earlierSnapshots, 9);

    auto cube = database.taughtObject("cube"), whole = database.taughtObject("whole");
    ASSERT_TRUE(cube && whole);
    EXPECT_NEAR(double(cube->snapshots.size()), double(whole->snapshots.size()), 1.0);
    std::map<int, Eigen::Vector3d> wholeAt;
    for (const auto& s : whole->snapshots)
        if (s.cameraFromGripper) wholeAt[s.number] = s.cameraFromGripper->translation();
    std::set<int> numbers;
    int compared = 0;
    for (const auto& s : cube->snapshots) {
        EXPECT_TRUE(numbers.insert(s.number).second) << "snapshot number " << s.number << " twice";
        if (!s.cameraFromGripper || !wholeAt.count(s.number)) continue;
        EXPECT_LT((s.cameraFromGripper->translation() - wholeAt[s.number]).norm(), 0.01) << "snapshot " << s.number;
        ++compared;
    }
    EXPECT_GE(compared, int(whole->snapshots.size()) - 1);
    EXPECT_GE(*numbers.rbegin(), 16) << "the second half of the square is missing";
    EXPECT_TRUE(database.check().empty());
}

// Issue 40: at the camera's rate a complete session took 27 of the 60 snapshots its bar counted:
// snapshots were counted in processed frames, so every dropped frame pushed the rest later. They
// are on the grid of camera frames now, and the session ends with the snapshots it planned.
TEST(TeachingSession, AtTheCameraRateACompleteSessionTakesTheSnapshotsItPlanned) {
    hw::Settings settings;
    settings.region.mode = "image";  // slower than the camera here: frames drop
    settings.sim.arm_speed_mps = 0.25;  // a shorter square (in real time)
    hw::TeachingRequest request = armTraining(0);
    request.realTime = true, request.nativeRate = true;
    hw::TeachingSession session(settings, request);
    const int planned = session.plannedSnapshots();
    hw::SessionOutcome out = session.run({});
    EXPECT_GT(out.droppedFrames, 0) << "nothing dropped: the test shows nothing";
    EXPECT_NEAR(double(out.snapshots.size()), double(planned), 1.0)
        << out.frames << " frames, " << out.droppedFrames << " dropped";
}

// Issue 40: "frame 98 ... 76 processed, 35 dropped": the drop count was the runner's at the time
// the result came, later frames included. Each frame's counts now add up to the frames delivered
// up to it.
TEST(TeachingSession, ProcessedAndDroppedAddUpToTheFramesDeliveredSoFar) {
    hw::Settings settings;
    settings.region.mode = "image";  // SIFT over whole images: slower than 15 Hz here, so frames drop
    hw::TeachingRequest request = armTraining(3);
    request.realTime = true, request.nativeRate = true;  // a 15 Hz camera
    hw::TeachingSession session(settings, request);
    std::atomic<int64_t> first{-1}, checked{0}, mismatches{0}, dropped{0};
    hw::SessionHooks hooks;
    hooks.onFrame = [&](const hw::SessionFrame& f) {
        if (first < 0) first = f.frame.index;
        const int64_t delivered = f.frame.index - first + 1;
        mismatches += f.processedFrames + f.droppedFrames != delivered;
        dropped = f.droppedFrames;
        ++checked;
    };
    session.run(hooks);
    EXPECT_GT(checked.load(), 5);
    EXPECT_EQ(mismatches.load(), 0) << "of " << checked.load() << " frames (" << dropped.load() << " dropped by the last)";
}
