// heft extract / extract-eval on real point clouds (../shared/data/pointclouds): the mug scene
// gives one plane and the mug as one cluster; on mOSD scenes LCCP separates stacked and touching
// objects that Euclidean clustering merges; bad clouds are clear errors.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace heft::test;
namespace fs = std::filesystem;

TEST(CliExtract, MugSceneGivesOnePlaneAndTheMug) {
    HEFT_SKIP_WITHOUT("pointclouds/table_scene_mug_stereo_textured.pcd");
    auto dir = scratch("extract-mug");
    auto r = runHeft({"extract", "--cloud", shared("pointclouds/table_scene_mug_stereo_textured.pcd").string(), "--json",
                      (dir / "mug.json").string(), "--labels-out", (dir / "labels.pcd").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(dir / "mug.json");
    ASSERT_EQ(j["plane"]["coefficients"].size(), 4u);
    EXPECT_GT(j["plane"]["inliers"].get<int>(), 1000);
    ASSERT_EQ(j["clusters"].size(), 1u);
    EXPECT_EQ(j["clusters"][0]["id"], 2);
    EXPECT_GT(j["clusters"][0]["points"].get<int>(), 5000);
    EXPECT_NEAR(j["clusters"][0]["centroid"][2].get<double>(), 0.75, 0.1);
    EXPECT_GT(fs::file_size(dir / "labels.pcd"), 1000u);
}

TEST(CliExtract, LccpSeparatesStackedObjects) {
    HEFT_SKIP_WITHOUT("pointclouds/mosd/learn21.pcd");
    auto dir = scratch("extract-mosd");
    auto cloud = shared("pointclouds/mosd/learn21.pcd").string();
    auto e = runHeft({"extract-eval", "--cloud", cloud, "--json", (dir / "e.json").string()});
    auto l = runHeft({"extract-eval", "--cloud", cloud, "--method", "lccp", "--json", (dir / "l.json").string()});
    ASSERT_EQ(e.exitCode, 0) << e.err;
    ASSERT_EQ(l.exitCode, 0) << l.err;
    auto je = readJson(dir / "e.json"), jl = readJson(dir / "l.json");
    EXPECT_EQ(je["objects"], 3);
    EXPECT_GE(jl["recall50"].get<double>(), 0.99);
    EXPECT_GT(jl["recall50"].get<double>(), je["recall50"].get<double>());
    EXPECT_GT(jl["mean_best_iou"].get<double>(), 0.9);
}

TEST(CliExtract, BadCloudsAreClearErrors) {
    auto dir = scratch("extract-bad");
    auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    };
    std::string header = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n";
    struct Case {
        std::string file, expect;
    } cases[] = {
        {write("truncated.pcd", header + "0 0 1\n"), "truncated.pcd"},
        {write("noxyz.pcd", "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                            "POINTS 1\nDATA ascii\n1 2\n"), "no 'x' field"},
        {write("nan.pcd", header + "nan nan nan\nnan nan nan\nnan nan nan\n"), "NaN"},
        {(dir / "missing.pcd").string(), "no such file"},
        {dir.string(), "not a regular file"},  // PCL's reader looped forever on a folder
        {"/dev/null", "not a regular file"},
        {write("empty.pcd", ""), "empty"},
        {write("comment.pcd", "# .PCD v0.7"), "no DATA line"},
        {write("xu.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE U F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n"),
         "'x' must be one 4-byte float"},
    };
    for (const auto& c : cases) {
        auto r = runHeft({"extract", "--cloud", c.file, "--json", (dir / "out.json").string()});
        EXPECT_EQ(r.exitCode, 2) << c.file;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.file << ": " << r.err;
    }
    // No plane: three points on a line.
    auto line = write("line.pcd", header + "0 0 1\n0.1 0 1\n0.2 0 1\n");
    auto r = runHeft({"extract", "--cloud", line, "--json", (dir / "out.json").string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("plane"), std::string::npos) << r.err;
}
