// The one teaching session both front ends run (hw/session/teaching_session.h): its rules hold
// wherever it is started from.
#include "core/db/object_database.h"
#include "core/error.h"
#include "hw/session/teaching_session.h"

#include "../support/scratch.h"

#include <gtest/gtest.h>

#include <atomic>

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
