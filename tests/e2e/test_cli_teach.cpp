// train-arm, teach and experiment end to end on the simulated rig, small (few snapshots and
// objects) but asserting on the numbers; and the ways a teaching session can go wrong.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// An arm database trained once for the tests that need one (4 snapshots: 21 frames).
fs::path trainedArm() {
    static fs::path db = [] {
        auto p = scratch("teach") / "arm.yml";
        auto r = runHeft({"train-arm", "--source", "sim", "--db", p.string(), "--snapshots", "4"});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return p;
    }();
    return db;
}

fs::path copyOf(const fs::path& db, const std::string& name) {
    auto p = scratch(name) / "db.yml";
    fs::copy_file(db, p);
    return p;
}

}  // namespace

TEST(CliTeach, TrainThenTeachStoresLabelledSnapshots) {
    auto db = copyOf(trainedArm(), "teach-ok");
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "4"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("taught 'mug'"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("4 snapshots"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("snapshots"), std::string::npos);  // the progress line
    std::string stored = slurp(db);
    EXPECT_NE(stored.find("name: mug"), std::string::npos);
    // Teaching it again needs --replace; the refusal leaves the file as it was.
    auto again = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "4"});
    EXPECT_NE(again.exitCode, 0);
    EXPECT_NE(again.err.find("--replace"), std::string::npos);
    EXPECT_EQ(slurp(db), stored);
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
}

TEST(CliTeach, TeachingWithoutAnArmDatabaseIsRefused) {
    auto db = scratch("teach-noarm") / "db.yml";
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("train-arm"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db));
}

TEST(CliTeach, AnArmDatabaseOfAnotherDescriptorSizeIsRefused) {
    auto db = scratch("teach-64") / "db.yml";
    std::ofstream(db) << "%YAML:1.0\nheft_feature_store: 1\ndescriptor_size: 64\narm:\n  source: other\n"
                         "  snapshots: 1\n  descriptors: !!opencv-matrix\n    rows: 2\n    cols: 64\n    dt: f\n"
                         "    data: [" + [] { std::string s; for (int i = 0; i < 128; ++i) s += (i ? ", " : "") + std::string("1."); return s; }() +
                         "]\n  groups: [1., 2.]\nobjects: []\n";
    std::string before = slurp(db);
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("64-value descriptors"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(db), before);
}

TEST(CliTeach, AForeignFileIsLeftUntouched) {
    auto db = scratch("teach-foreign") / "notes.txt";
    std::ofstream(db) << "not a database\n";
    auto r = runHeft({"train-arm", "--source", "sim", "--db", db.string(), "--snapshots", "2"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("not a Heft feature database"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(db), "not a database\n");
}

TEST(CliTeach, ASourceThatStopsLosesNothingStored) {
    auto db = copyOf(trainedArm(), "teach-stop");
    std::string before = slurp(db);
    auto r = runHeft({"teach", "--source", "sim", "--object", "mug", "--db", db.string(), "--snapshots", "4", "--set",
                      "sim.fail_after_frames=8"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("stopped delivering frames"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("nothing was stored"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(db), before);
}

TEST(CliTeach, ASessionCancelledHalfWayLosesNothingStored) {
    auto db = copyOf(trainedArm(), "teach-cancel");
    std::string before = slurp(db);
    auto r = runHeftInterrupted({"teach", "--source", "sim", "--object", "mug", "--db", db.string()}, 3.0);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("cancelled"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(db), before);
    EXPECT_FALSE(fs::exists(db.string() + ".tmp"));
}

TEST(CliTeach, UnknownSourceOrExperimentIsAClearError) {
    auto r = runHeft({"train-arm", "--source", "firewire", "--db", "/tmp/x.yml"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("firewire"), std::string::npos);
    auto e = runHeft({"experiment", "table9", "--json", "/tmp/x.json"});
    EXPECT_EQ(e.exitCode, 2);
    EXPECT_NE(e.err.find("table9"), std::string::npos);
}
