// sim-record, stereo-eval, stereo-thresholds, track-thresholds, demo and params, end to end.
#include "cli_runner.h"

#include <gtest/gtest.h>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {
fs::path record(int frames, const std::vector<std::string>& extra = {}) {
    auto dir = scratch("sim") / "rec";
    std::vector<std::string> args{"sim-record", "--frames", std::to_string(frames), "--out", dir.string(), "--seed", "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = runHeft(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return dir;
}
}  // namespace

TEST(CliSim, RecordingLayout) {
    auto dir = record(2);
    for (const char* f : {"calib.yml", "meta.yml", "frames.csv", "left/000000.png", "right/000001.png",
                          "gt/labels/000000.png", "gt/depth/000001.png", "gt/surfaces.csv"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
}

TEST(CliSim, PaperModeOnTheSimulatedRig) {
    auto dir = record(6);
    auto out = dir.parent_path() / "eval.json";
    auto r = runHeft({"stereo-eval", "--recording", dir.string(), "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    EXPECT_EQ(j["frames"].get<int>(), 6);
    EXPECT_GT(j["features_per_frame"].get<double>(), 400);
    // The paper reports 1.3% on its lab scene; this scene gives 1.3-2% (see README, "Figures").
    EXPECT_LE(j["incorrect_rate"].get<double>(), 0.02);
    EXPECT_LE(j["away_from_depth_edges"]["incorrect_rate"].get<double>(), 0.016);
    EXPECT_LT(j["mean_relative_depth_error"].get<double>(), 0.01);
    EXPECT_TRUE(j["by_surface_class"].contains("held_object"));
}

TEST(CliSim, ImprovedModeOnPhotographicTextures) {
    HEFT_SKIP_WITHOUT("textures/baboon.jpg");
    auto dir = record(4, {"--textures", shared("textures").string()});
    auto paper = dir.parent_path() / "paper.json", improved = dir.parent_path() / "improved.json";
    ASSERT_EQ(runHeft({"stereo-eval", "--recording", dir.string(), "--json", paper.string()}).exitCode, 0);
    ASSERT_EQ(runHeft({"stereo-eval", "--recording", dir.string(), "--mode", "improved", "--json", improved.string()})
                  .exitCode,
              0);
    auto p = readJson(paper), i = readJson(improved);
    EXPECT_LT(p["mean_relative_depth_error"].get<double>(), 0.01);
    EXPECT_LE(i["incorrect_rate"].get<double>(), 0.01);
    EXPECT_LT(i["incorrect_rate"].get<double>(), p["incorrect_rate"].get<double>());
    EXPECT_LT(i["mean_relative_depth_error"].get<double>(), p["mean_relative_depth_error"].get<double>());
}

TEST(CliSim, ThresholdStudySeparatesCorrespondingFromRandomPairs) {
    auto dir = record(2);
    auto out = dir.parent_path() / "t.json";
    auto r = runHeft({"stereo-thresholds", "--recording", dir.string(), "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    EXPECT_GT(j["corresponding_pairs"].get<int>(), 500);
    EXPECT_LT(j["orientation"]["median_deg"].get<double>(), 5);
    EXPECT_LT(j["descriptor"]["corresponding_mean"].get<double>(), 250);
    EXPECT_GT(j["descriptor"]["random_mean"].get<double>(), 450);  // paper: 534 +- 65
    EXPECT_EQ(j["figure3"]["corresponding"].size(), 29u);          // 0, 25, ..., 700
}

// Figure 4: the held object's features drift more the more frames lie between them, and on the
// simulated rig as much as on the paper's camera (100 +- 50, 1.3 +- 1.2 deg after 3 frames).
TEST(CliSim, TrackThresholdStudyMeasuresTheDriftOfTheHeldObject) {
    auto dir = scratch("track-thresholds") / "rec";
    auto rec = runHeft({"record", "--source", "sim", "--frames", "16", "--out", dir.string()});
    ASSERT_EQ(rec.exitCode, 0) << rec.err;
    auto out = dir.parent_path() / "t.json";
    auto r = runHeft({"track-thresholds", "--recording", dir.string(), "--max-gap", "6", "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    ASSERT_EQ(j["figure4"].size(), 6u);
    const auto& g1 = j["figure4"][0];
    const auto& g3 = j["figure4"][2];
    const auto& g6 = j["figure4"][5];
    EXPECT_GT(g1["pairs"].get<int>(), 100);
    EXPECT_LT(g1["descriptor_median"].get<double>(), g6["descriptor_median"].get<double>());
    EXPECT_LT(g3["descriptor_median"].get<double>(), 200);
    EXPECT_LT(g3["orientation_median_deg"].get<double>(), 4);
    EXPECT_GT(j["suggested"]["descriptor_threshold"].get<double>(), g3["descriptor_median"].get<double>());
    EXPECT_LT(j["suggested"]["descriptor_threshold"].get<double>(), 450);  // unrelated features: 540 +- 58
    EXPECT_GT(j["current"]["fraction_within_descriptor"].get<double>(), 0.8);

    auto bad = runHeft({"track-thresholds", "--recording", dir.string(), "--gap", "9", "--max-gap", "6", "--json",
                        (dir.parent_path() / "u.json").string()});
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.err.find("--gap"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir.parent_path() / "u.json"));
}

TEST(CliSim, DemoRunsTheMainJob) {
    auto out = scratch("demo") / "demo.json";
    auto r = runHeft({"demo", "--frames", "3", "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("summary"), std::string::npos);
    auto j = readJson(out);
    EXPECT_EQ(j["frames"].get<int>(), 3);
    EXPECT_GT(j["features_per_frame"].get<double>(), 300);
}

TEST(CliSim, ParamsListsEveryParameterWithUnitAndDefault) {
    auto out = scratch("params") / "p.json";
    auto r = runHeft({"params", "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    bool found = false;
    for (const auto& p : j)
        if (p["name"] == "stereo.orientation_threshold_deg") {
            found = true;
            EXPECT_EQ(p["default"], "13");
            EXPECT_EQ(p["unit"], "deg");
        }
    EXPECT_TRUE(found);
    auto text = runHeft({"params"});
    EXPECT_NE(text.out.find("sim.baseline_m = 0.12 [m]"), std::string::npos) << text.out.substr(0, 400);
}
