// The paper's Tables 1-3, run small (two objects, six snapshots each) on the shared photographs,
// asserting the shape of each result. The full experiments are `heft experiment` (see README).
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <map>

using namespace heft::test;

namespace {

nlohmann::json experiment(const std::string& table, std::vector<std::string> extra = {}) {
    auto out = scratch("exp-" + table) / "out.json";
    std::vector<std::string> args{"experiment", table, "--objects", "2", "--snapshots", "6", "--mode", "improved",
                                  "--textures", shared("textures").string(), "--json", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = runHeft(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("paper"), std::string::npos);  // printed beside the paper's table
    return readJson(out);
}

const nlohmann::json& row(const nlohmann::json& j, const std::string& config) {
    for (const auto& r : j["rows"])
        if (r["config"] == config) return r;
    ADD_FAILURE() << "no row " << config;
    static nlohmann::json none = nlohmann::json::object();
    return none;
}

double v(const nlohmann::json& r, const char* key) { return r.at(key).get<double>(); }

}  // namespace

TEST(CliExperiment, Table1SeparatesObjectFromArm) {
    HEFT_SKIP_WITHOUT("textures");
    auto j = experiment("table1");
    EXPECT_EQ(j["objects"].get<int>(), 2);
    const auto& r = row(j, "baseline");
    EXPECT_GE(v(r, "true_object"), 30.0);
    EXPECT_GE(v(r, "true_arm"), 100.0);
    EXPECT_GE(v(r, "object_precision"), 0.85);  // the whole square gives 0.95 and more (README)
    EXPECT_GE(v(r, "arm_precision"), 0.95);
}

// Issue 43: several texture folders in one run, each its own table on the same seed.
TEST(CliExperiment, Table1SweepsTextureFolders) {
    HEFT_SKIP_WITHOUT("textures");
    HEFT_SKIP_WITHOUT("recognition/grocery/models");
    const auto out = scratch("exp-sweep") / "out.json";
    const std::string sets = shared("textures").string() + "," + shared("recognition/grocery/models").string();
    auto r = runHeft({"experiment", "table1", "--objects", "2", "--snapshots", "4", "--textures", sets, "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    ASSERT_EQ(j["sweep"].size(), 2u);
    ASSERT_EQ(j["summary"].size(), 2u);  // table1: one configuration per folder
    EXPECT_EQ(j["sweep"][1]["textures"], shared("recognition/grocery/models").string());
    for (const auto& row : j["summary"]) {
        EXPECT_GE(v(row, "object_precision"), 0.8) << row.dump();
        EXPECT_GE(v(row, "arm_precision"), 0.9) << row.dump();
    }
    EXPECT_EQ(r.out.find("textures " + shared("textures").string()) != std::string::npos, true) << r.out;
    auto refused = runHeft({"experiment", "table1", "--objects", "2", "--textures", sets, "--features-csv",
                            (scratch("exp-sweep") / "f.csv").string(), "--json", out.string()});
    EXPECT_EQ(refused.exitCode, 2);
    EXPECT_NE(refused.err.find("--features-csv takes one texture folder"), std::string::npos) << refused.err;
    auto missing = runHeft({"experiment", "table1", "--objects", "2", "--textures", sets + ",/nonexistent", "--json", out.string()});
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("--textures: /nonexistent is not a folder"), std::string::npos) << missing.err;
    EXPECT_EQ(missing.out.find("textures "), std::string::npos) << "nothing ran before the refusal";
}

TEST(CliExperiment, Table2TheMotionFilterRemovesTheDistractor) {
    HEFT_SKIP_WITHOUT("textures");
    auto j = experiment("table2");
    const auto& off = row(j, "filtering disabled");
    const auto& on = row(j, "filtering enabled");
    EXPECT_GT(off["false_object_on"]["distractor"].get<double>(), 5.0);
    EXPECT_GE(v(off, "false_object"), 3.0 * v(on, "false_object"));
    EXPECT_GE(v(on, "true_object"), 0.8 * v(off, "true_object"));
}

TEST(CliExperiment, Table3RefinementRemovesTheMarker) {
    HEFT_SKIP_WITHOUT("textures");
    // The paper's mechanism alone: over the first third of the square Heft's arm-shape test
    // already calls most of the marker arm (over the whole square it does not: README).
    auto j = experiment("table3", {"--set", "arm.shape_radius_m=0"});
    const auto& off = row(j, "refinement disabled");
    const auto& on = row(j, "refinement enabled");
    EXPECT_GT(off["false_object_on"]["marker"].get<double>(), 5.0);
    EXPECT_LE(v(on, "false_object"), 0.5 * v(off, "false_object"));
    EXPECT_GE(v(on, "true_object"), 0.8 * v(off, "true_object"));
}

TEST(CliExperiment, BadArgumentsAreRefused) {
    auto r = runHeft({"experiment", "table3", "--objects", "1", "--json", (scratch("unused") / "x.json").string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("at least 2"), std::string::npos);
    auto none = runHeft({"experiment", "--json", (scratch("unused") / "x.json").string()});
    EXPECT_EQ(none.exitCode, 2);
}

// Issue 22, small: one cube taught with the square and with the all-aspect motion in two grasps
// (the arm at its top speed, so that the sessions are short), seen from the front and from the back.
TEST(CliExperiment, AspectsTheAllAspectModelIsRecognisedFromBehind) {
    HEFT_SKIP_WITHOUT("textures");
    auto dir = scratch("exp-aspects");
    auto out = dir / "out.json";
    auto r = runHeft({"experiment", "aspects", "--objects", "1", "--yaw-step", "180", "--pitches", "0", "--mode", "improved",
                      "--textures", shared("textures").string(), "--grasps", "0,90", "--set", "sim.arm_speed_mps=0.25", "--json", out.string(),
                      "--out", (dir / "dbs").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    EXPECT_EQ(j["views"], "free");
    EXPECT_EQ(j["turn_interval_frames"], 3);  // the turning motions' snapshot interval; the square keeps the paper's 5
    for (const auto& line : j["summary"])
        if (line["object"] == "cube 0") {
            EXPECT_EQ(line["grasps"].get<int>(), line["motion"] == "square" ? 1 : 2) << line;
        }
    // The all-aspect database holds the cube's two grasps as two sessions.
    auto info = dir / "info.json";
    r = runHeft({"db", "info", (dir / "dbs" / "aspects-all-aspect.heftdb").string(), "--json", info.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const auto& o : readJson(info)["objects"])
        if (o["name"] == "cube 0") {
            EXPECT_EQ(o["sessions"].get<int>(), 2) << o;
        }
    ASSERT_EQ(j["rows"].size(), 4u);  // 2 motions x 2 yaws
    std::map<std::pair<std::string, double>, nlohmann::json> at;
    for (const auto& row : j["rows"]) at[{row["motion"].get<std::string>(), row["yaw_deg"].get<double>()}] = row;
    const auto& squareBack = at[{"square", 180.0}];
    const auto& allFront = at[{"all-aspect", 0.0}];
    const auto& allBack = at[{"all-aspect", 180.0}];
    EXPECT_GT(allFront["detected"].get<double>(), 0.4) << allFront;
    EXPECT_GT(allBack["detected"].get<double>(), squareBack["detected"].get<double>() + 0.3) << allBack << squareBack;
    for (const auto& row : j["rows"]) {
        EXPECT_LE(row["false"].get<double>(), 0.01) << row;
        EXPECT_EQ(row["false_inliers"].get<int>() + row["false_beside_detection"].get<int>() +
                      row["false_without_detection"].get<int>(),
                  row["false_matches"].get<int>())
            << row;
    }
    for (const auto& line : j["summary"])
        if (line["object"] == "cube 0") {
            // Every pitch of a yaw together (here one pitch): the least over yaws is the level views' least.
            EXPECT_NEAR(line["min_detected_over_yaw"].get<double>(), line["min_detected_over_yaw_at_pitch_0"].get<double>(), 1e-9) << line;
        } else {
            EXPECT_LE(line["max_false_per_view"].get<double>(), 0.01) << line;
        }
    // The front view's pose against the simulator's truth (the model's frame is the gripper's).
    ASSERT_FALSE(allFront["pose_error_mm"].is_null()) << allFront;
    EXPECT_LT(allFront["pose_error_mm"].get<double>(), 20.0);
    EXPECT_LT(allFront["pose_error_deg"].get<double>(), 15.0);
}

TEST(CliExperiment, AspectsRefusesBadAngles) {
    auto out = (scratch("unused") / "a.json").string();
    auto r = runHeft({"experiment", "aspects", "--pitches", "0,80", "--json", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("tilt limit"), std::string::npos) << r.err;
    r = runHeft({"experiment", "aspects", "--pitches", "zero", "--json", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("'zero' is not an angle"), std::string::npos) << r.err;
    r = runHeft({"experiment", "aspects", "--motions", "square,spin", "--json", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("unknown motion 'spin'"), std::string::npos) << r.err;
    r = runHeft({"experiment", "aspects", "--grasps", "0,45", "--json", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("by its edges"), std::string::npos) << r.err;
    r = runHeft({"experiment", "aspects", "--turn-interval-frames", "0", "--json", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--turn-interval-frames (snapshot.turn_interval_frames): snapshot.turn_interval_frames must be in [1, 100000], got 0"),
              std::string::npos) << r.err;
    r = runHeft({"experiment", "aspects", "--views", "sideways", "--json", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("'sideways'"), std::string::npos) << r.err;
    r = runHeft({"teach", "--object", "x", "--db", (scratch("unused") / "g.heftdb").string(), "--set", "sim.grasp_yaw_deg=30"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("sim.grasp_yaw_deg"), std::string::npos) << r.err;
    r = runHeft({"teach", "--object", "x", "--db", (scratch("unused") / "m.heftdb").string(), "--motion", "spin"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("sim.motion"), std::string::npos) << r.err;
}
