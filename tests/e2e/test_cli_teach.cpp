// train-arm, teach and experiment end to end on the simulated rig, small (few snapshots and
// objects) but asserting on the numbers; and the ways a teaching session can go wrong.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <sqlite3.h>

#include <fstream>
#include <iostream>
#include <random>
#include <regex>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

// An arm database trained once for the tests that need one (4 snapshots: 21 frames).
fs::path trainedArm() {
    static fs::path db = [] {
        auto p = scratch("teach") / "arm.heftdb";
        auto r = runHeft({"train-arm", "--source", "sim", "--db", p.string(), "--snapshots", "4"});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return p;
    }();
    return db;
}

fs::path copyOf(const fs::path& db, const std::string& name) {
    auto p = scratch(name) / "db.heftdb";
    fs::copy_file(db, p);
    return p;
}

nlohmann::json dbInfo(const fs::path& db) {
    auto out = db.parent_path() / "info.json";
    auto r = runHeft({"db", "info", db.string(), "--json", out.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.exitCode == 0 ? readJson(out) : nlohmann::json::object();
}

int64_t objectSnapshots(const nlohmann::json& info, const std::string& name) {
    for (const auto& o : info["per_object"])
        if (o["name"] == name) return o["snapshots"].get<int64_t>();
    return 0;
}

void expectCheckPasses(const fs::path& db) {
    auto r = runHeft({"db", "check", db.string()});
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
}

}  // namespace

TEST(CliTeach, TrainThenTeachStoresLabelledSnapshots) {
    auto db = copyOf(trainedArm(), "teach-ok");
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "4"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("taught 'mug'"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("4 snapshots"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("snapshots"), std::string::npos);  // the progress line
    auto info = dbInfo(db);
    EXPECT_EQ(info["objects"], 1);
    EXPECT_EQ(objectSnapshots(info, "mug"), 4);
    EXPECT_GT(info["object_features"].get<int>(), 20);
    EXPECT_GT(info["arm_features"].get<int>(), 100);
    expectCheckPasses(db);
    // Teaching it again needs --replace; the refusal leaves the file as it was.
    std::string stored = readText(db);
    auto again = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "4"});
    EXPECT_NE(again.exitCode, 0);
    EXPECT_NE(again.err.find("--replace"), std::string::npos);
    EXPECT_EQ(readText(db), stored);
    // --replace swaps the old session for the new one.
    auto replaced = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "3",
                             "--replace"});
    ASSERT_EQ(replaced.exitCode, 0) << replaced.err;
    info = dbInfo(db);
    EXPECT_EQ(objectSnapshots(info, "mug"), 3);
    EXPECT_EQ(info["sessions"], 2);  // arm training + the new teaching session
    // The simulated arm reports its pose with every frame: every snapshot keeps it (issue 22).
    EXPECT_EQ(info["posed_snapshots"], info["snapshots"]);
    EXPECT_GT(info["posed_snapshots"].get<int>(), 3);
}

TEST(CliTeach, RefinementAcrossTheStoredObjects) {
    auto db = copyOf(trainedArm(), "teach-refine");
    auto a = runHeft({"teach", "--source", "sim", "--object", "a", "--db", db.string(), "--snapshots", "3"});
    ASSERT_EQ(a.exitCode, 0) << a.err;
    auto b = runHeft({"teach", "--source", "sim", "--object", "b", "--db", db.string(), "--snapshots", "3", "--set",
                      "sim.object=can", "--set", "sim.object_index=1", "--set", "refine.enabled=true"});
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_NE(b.out.find("refinement across 2 objects"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("(2 objects)"), std::string::npos) << b.out;
    expectCheckPasses(db);
}

TEST(CliTeach, TeachingWithoutAnArmDatabaseIsRefused) {
    auto db = scratch("teach-noarm") / "db.heftdb";
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("train-arm"), std::string::npos) << r.err;
}

TEST(CliTeach, AnArmDatabaseOfAnotherDescriptorSizeIsRefused) {
    auto db = copyOf(trainedArm(), "teach-64");
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(h, "UPDATE features SET descriptor = zeroblob(64), descriptor_len = 64", nullptr, nullptr,
                           nullptr), SQLITE_OK);
    sqlite3_close(h);
    std::string before = readText(db);
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("64 values"), std::string::npos) << r.err;
    EXPECT_EQ(readText(db), before);
    auto check = runHeft({"db", "check", db.string()});
    EXPECT_EQ(check.exitCode, 1);
    EXPECT_NE(check.err.find("descriptor length is not 128"), std::string::npos) << check.err;
}

TEST(CliTeach, AForeignFileIsLeftUntouched) {
    auto db = scratch("teach-foreign") / "notes.txt";
    std::ofstream(db) << "not a database\n";
    auto r = runHeft({"train-arm", "--source", "sim", "--db", db.string(), "--snapshots", "2"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("not an SQLite database"), std::string::npos) << r.err;
    EXPECT_EQ(readText(db), "not a database\n");
}

TEST(CliTeach, ASourceThatStopsKeepsTheCommittedSnapshots) {
    auto db = copyOf(trainedArm(), "teach-stop");
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "4", "--set",
                      "sim.fail_after_frames=16"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("stopped delivering frames"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("marked incomplete"), std::string::npos) << r.err;
    auto info = dbInfo(db);
    EXPECT_EQ(info["incomplete_sessions"], 1);
    EXPECT_GE(objectSnapshots(info, "mug"), 1);  // frames 0-15 with a 5-frame interval
    EXPECT_GT(info["arm_features"].get<int>(), 100);  // the arm database is untouched
    expectCheckPasses(db);
    // Not taught: teaching it again needs no --replace, and replaces the interrupted session.
    auto again = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "2"});
    ASSERT_EQ(again.exitCode, 0) << again.err;
    info = dbInfo(db);
    EXPECT_EQ(info["incomplete_sessions"], 0);
    EXPECT_EQ(objectSnapshots(info, "mug"), 2);
}

// --resume: an interrupted object gets more snapshots, its stopped session's kept (they join);
// resuming what the database does not hold, or resuming and replacing at once, is refused.
TEST(CliTeach, ResumeAddsToAnInterruptedObject) {
    auto db = copyOf(trainedArm(), "teach-resume");
    auto stopped = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "4", "--set",
                            "sim.fail_after_frames=16"});
    ASSERT_EQ(stopped.exitCode, 2) << stopped.err;
    const int64_t kept = objectSnapshots(dbInfo(db), "mug");
    ASSERT_GE(kept, 1);
    auto none = runHeft({"teach", "--source", "sim", "--object", "cup", "--db", db.string(), "--snapshots", "2", "--resume"});
    EXPECT_EQ(none.exitCode, 2);
    EXPECT_NE(none.err.find("holds no object named 'cup' to resume"), std::string::npos) << none.err;
    auto both = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--resume", "--replace"});
    EXPECT_EQ(both.exitCode, 2);
    EXPECT_NE(both.err.find("choose one"), std::string::npos) << both.err;
    auto resumed = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "2", "--resume"});
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
    auto info = dbInfo(db);
    EXPECT_EQ(info["incomplete_sessions"], 0);
    EXPECT_EQ(info["sessions"], 3);  // the arm's, the stopped one and the resumed one
    EXPECT_EQ(objectSnapshots(info, "mug"), kept + 2);
    expectCheckPasses(db);
}

// At its native rate the rig delivers in real time, like a camera: a source faster than the
// pipeline (60 Hz here) has frames dropped, oldest first, and counted; the snapshots are still taken.
TEST(CliTeach, ALiveSourceFasterThanThePipelineDropsAndCountsFrames) {
    auto db = copyOf(trainedArm(), "teach-live");
    // Whole images (the paper's detection): no pipeline on two cores takes SIFT of two whole
    // 640x480 images 60 times a second, so frames must be dropped.
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "2", "--native-rate",
                      "--set", "sim.frame_rate_hz=60", "--set", "region.mode=image"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"((\d+) frames at 60.00 Hz \((\d+) processed, (\d+) dropped\), 2 snapshots)")))
        << r.out;
    const long delivered = std::stol(m[1]), processed = std::stol(m[2]), dropped = std::stol(m[3]);
    EXPECT_GT(dropped, 0);
    EXPECT_EQ(processed + dropped, delivered);
    EXPECT_GE(delivered, 2 * 5);  // a snapshot every fifth camera frame, dropped ones counted
    EXPECT_GE(processed, 2);
    EXPECT_EQ(objectSnapshots(dbInfo(db), "mug"), 2);
}

TEST(CliTeach, ASessionCancelledHalfWayKeepsTheDatabaseValid) {
    auto db = copyOf(trainedArm(), "teach-cancel");
    auto r = runHeftInterrupted({"teach", "--source", "sim", "--object", "mug", "--db", db.string()}, 3.0);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("cancelled"), std::string::npos) << r.err;
    auto info = dbInfo(db);
    EXPECT_EQ(info["incomplete_sessions"], 1);
    EXPECT_GT(info["arm_features"].get<int>(), 100);
    expectCheckPasses(db);
}

// Killed (SIGKILL) at random moments, 20 times: the database passes `heft db check` every time,
// and every snapshot committed by an earlier run is still there.
TEST(CliTeach, KilledAtRandomMomentsNeverCorruptsTheDatabase) {
    auto db = copyOf(trainedArm(), "teach-kill");
    std::mt19937 rng(20111207u);
    // After a random number of processed frames (a progress line each), from the first frame to
    // the last of 8 snapshots at 5 frames each: the moment depends on the session, not on the load.
    std::uniform_int_distribution<int> framesBeforeKill(1, 41);
    std::map<std::string, int64_t> committed;
    int64_t total = 0;
    for (int run = 0; run < 20; ++run) {
        std::string name = "obj" + std::to_string(run);
        int after = framesBeforeKill(rng);
        auto r = runHeftKilledAfter({"teach", "--source", "sim", "--object", name, "--db", db.string(), "--snapshots",
                                     "8", "--set", "sim.object_index=" + std::to_string(run % 10)},
                                    ": frame ", after, "KILL");
        auto check = runHeft({"db", "check", db.string()});
        ASSERT_EQ(check.exitCode, 0) << "after a kill at frame " << after << ": " << check.out << check.err;
        auto info = dbInfo(db);
        for (const auto& [object, snapshots] : committed)
            EXPECT_EQ(objectSnapshots(info, object), snapshots) << object << " lost snapshots at run " << run;
        committed[name] = objectSnapshots(info, name);
        total += committed[name];
        EXPECT_GT(info["arm_features"].get<int>(), 100);
    }
    EXPECT_GT(total, 0) << "no run lived long enough to commit a snapshot";
    std::cout << "[ kill test ] " << total << " snapshots committed over 20 killed runs\n";
}

TEST(CliTeach, UnknownSourceOrExperimentIsAClearError) {
    auto r = runHeft({"train-arm", "--source", "firewire", "--db", (scratch("unused") / "x.heftdb").string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("firewire"), std::string::npos);
    auto e = runHeft({"experiment", "table9", "--json", (scratch("unused") / "x.json").string()});
    EXPECT_EQ(e.exitCode, 2);
    EXPECT_NE(e.err.find("table9"), std::string::npos);
}

TEST(CliDb, InfoCheckExportImportMerge) {
    auto a = copyOf(trainedArm(), "db-a");
    ASSERT_EQ(runHeft({"teach", "--source", "sim", "--object", "mug", "--db", a.string(), "--snapshots", "2"}).exitCode, 0);
    auto dir = a.parent_path();
    auto json = dir / "a.json";
    auto e = runHeft({"db", "export", a.string(), "--json", json.string()});
    ASSERT_EQ(e.exitCode, 0) << e.err;
    auto exported = readJson(json);
    EXPECT_EQ(exported["objects"][0]["name"], "mug");
    EXPECT_EQ(exported["sessions"][1]["snapshots"][0]["features"][0]["descriptor"].size(), 128u);
    auto b = dir / "b.heftdb";
    auto i = runHeft({"db", "import", b.string(), "--json", json.string()});
    ASSERT_EQ(i.exitCode, 0) << i.err;
    EXPECT_EQ(dbInfo(b)["object_features"], dbInfo(a)["object_features"]);
    // A database taught elsewhere merged in: both objects, one arm database.
    auto c = copyOf(trainedArm(), "db-c");
    ASSERT_EQ(runHeft({"teach", "--source", "sim", "--object", "cup", "--db", c.string(), "--snapshots", "2", "--set",
                       "sim.object_index=3"}).exitCode, 0);
    auto m = runHeft({"db", "merge", b.string(), c.string()});
    ASSERT_EQ(m.exitCode, 0) << m.err;
    auto info = dbInfo(b);
    EXPECT_EQ(info["objects"], 2);
    EXPECT_EQ(objectSnapshots(info, "cup"), 2);
    EXPECT_EQ(info["arm_features"], dbInfo(a)["arm_features"]);
    expectCheckPasses(b);
    // Two sources into a new database: session ids of both start at 1, the first one's arm wins.
    // c is a copy of a's trained arm: their common arm-training session is one session, copied
    // once (a merge adds only what the target does not hold yet, issue 41).
    auto fresh = dir / "fresh.heftdb";
    ASSERT_EQ(runHeft({"db", "merge", fresh.string(), a.string(), c.string()}).exitCode, 0);
    auto merged = dbInfo(fresh);
    EXPECT_EQ(merged["objects"], 2);
    EXPECT_EQ(merged["sessions"], 3);
    EXPECT_EQ(merged["arm_features"], dbInfo(a)["arm_features"]);
    expectCheckPasses(fresh);
    auto self = runHeft({"db", "merge", b.string(), b.string()});
    EXPECT_EQ(self.exitCode, 2);
    // Text output names what it found.
    auto text = runHeft({"db", "info", b.string()});
    EXPECT_NE(text.out.find("object 'cup'"), std::string::npos) << text.out;
    auto bad = runHeft({"db", "info", (dir / "missing.heftdb").string()});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("no such database"), std::string::npos) << bad.err;
}

// Issue 22: an object taught with another motion than the arm's training: the arm's shape check,
// which compares snapshots of the same number, is switched off for it and the operator is told.
TEST(CliTeach, AnotherMotionThanTheArmsTrainingSwitchesTheShapeCheckOff) {
    auto db = scratch("teach-motion") / "objects.heftdb";
    ASSERT_EQ(runHeft({"train-arm", "--db", db.string(), "--snapshots", "2"}).exitCode, 0);
    auto r = runHeft({"teach", "--object", "cube", "--db", db.string(), "--snapshots", "2", "--motion", "turn"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE((r.out + r.err).find("trained with the square motion and this session runs turn"), std::string::npos) << r.err;
    r = runHeft({"teach", "--object", "cube 2", "--db", db.string(), "--snapshots", "2"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ((r.out + r.err).find("shape check"), std::string::npos) << r.err;
}

// Every grasp in one command on the simulated rig: one session each, the later ones resumed into
// the first; a grasp the rig cannot hold is refused before anything moves or is stored.
TEST(CliTeach, GraspsTeachOneSessionPerGrasp) {
    auto db = copyOf(trainedArm(), "teach-grasps");
    auto bad = runHeft({"teach", "--source", "sim", "--object", "cube", "--db", db.string(), "--snapshots", "2",
                        "--grasps", "0,45"});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("--grasps '45'"), std::string::npos) << bad.err;
    EXPECT_EQ(objectSnapshots(dbInfo(db), "cube"), 0);
    auto empty = runHeft({"teach", "--source", "sim", "--object", "cube", "--db", db.string(), "--grasps", "0,,90"});
    EXPECT_EQ(empty.exitCode, 2);
    EXPECT_NE(empty.err.find("an empty grasp"), std::string::npos) << empty.err;
    auto notSim = runHeft({"teach", "--source", "recording:/nonexistent", "--object", "cube", "--db", db.string(),
                           "--grasps", "0,90"});
    EXPECT_EQ(notSim.exitCode, 2);
    EXPECT_NE(notSim.err.find("--grasps: only the simulated rig"), std::string::npos) << notSim.err;
    auto r = runHeft({"teach", "--source", "sim", "--object", "cube", "--db", db.string(), "--snapshots", "3",
                      "--grasps", "0,90"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("grasp 2 of 2, at 90 deg"), std::string::npos) << r.out;
    auto info = dbInfo(db);
    EXPECT_EQ(info["sessions"], 3);  // the arm's and one per grasp
    EXPECT_EQ(objectSnapshots(info, "cube"), 6);
    expectCheckPasses(db);
}
