// Paper 2's teaching path end to end: experiment rgbd (small) and radial-shapes with their
// numbers, rgbd-teach into the same database as manipulation, rgbd-recognize with positions,
// and the ways its input can be wrong.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <map>
#include <string>

using namespace heft::test;
namespace fs = std::filesystem;

TEST(CliRgbd, RadialShapesSeparatesWhatLocalCannot) {
    fs::path json = scratch("radial-shapes") / "rs.json";
    auto r = runHeft({"experiment", "radial-shapes", "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto d = readJson(json);
    // Paper 2, Figure 4.1: Local finds the shapes nearly identical (86-100%), Radial separates them (10-85%).
    EXPECT_GE(d["local"]["off_diagonal_min"].get<double>(), 0.80);
    EXPECT_LE(d["radial"]["off_diagonal_min"].get<double>(), 0.20);
    EXPECT_LE(d["radial"]["off_diagonal_max"].get<double>(), 0.90);
    EXPECT_EQ(d["local"]["matrix"].size(), 5u);
    EXPECT_DOUBLE_EQ(d["radial"]["matrix"][2][2].get<double>(), 1.0);
}

TEST(CliRgbd, ExperimentRecognisesObjectsFromOneView) {
    fs::path json = scratch("rgbd-experiment") / "rgbd.json";
    auto r = runHeft({"experiment", "rgbd", "--objects", "6", "--scenes", "5", "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto d = readJson(json);
    EXPECT_EQ(d["rows"].size(), 6u);  // radial|local x gray|cycolor|fused
    EXPECT_GE(d["segmentation_rate"].get<double>(), 0.9);
    std::map<std::string, double> rate;
    for (const auto& row : d["rows"]) {
        EXPECT_TRUE(row.contains("orientation") && row.contains("feature") && row.contains("recognition_rate"));
        EXPECT_EQ(row["confusion"].size(), 6u);
        rate[row["orientation"].get<std::string>() + " " + row["feature"].get<std::string>()] = row["recognition_rate"];
    }
    // The paper's result, small: Fused + Radial at least 0.79, Radial above Local (23 objects in 5 scenes).
    EXPECT_GE(rate["radial fused"], 0.79);
    EXPECT_GT(rate["radial fused"], rate["local fused"]);
    EXPECT_GT(rate["radial gray"], rate["local gray"]);
}

TEST(CliRgbd, TeachThenRecognizeInTheSameDatabase) {
    fs::path dir = scratch("rgbd-teach");
    fs::path db = dir / "objects.heftdb";
    // A database that also holds an object taught by manipulation.
    ASSERT_EQ(runHeft({"train-arm", "--source", "sim", "--db", db.string(), "--snapshots", "2"}).exitCode, 0);
    ASSERT_EQ(runHeft({"teach", "--source", "sim", "--object", "cube", "--db", db.string(), "--snapshots", "2"}).exitCode, 0);
    for (int k = 0; k < 4; ++k) {
        fs::path json = dir / ("teach" + std::to_string(k) + ".json");
        auto r = runHeft({"rgbd-teach", "--db", db.string(), "--name", "thing " + std::to_string(k), "--sim-object",
                          std::to_string(k), "--set", "rgbd_sim.objects=4", "--json", json.string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        auto d = readJson(json);
        EXPECT_GT(d["keypoints"].get<int>(), 50);
        EXPECT_LT(d["seconds"].get<double>(), 10.0);  // paper 2: 7 s from capture to a usable object
        EXPECT_NEAR(d["position_m"][2].get<double>(), 0.55, 0.15);
    }
    fs::path info = dir / "info.json";
    ASSERT_EQ(runHeft({"db", "info", db.string(), "--json", info.string()}).exitCode, 0);
    EXPECT_EQ(readJson(info)["rgbd_views"], 4);
    EXPECT_EQ(readJson(info)["objects"], 5);  // the cube and the four
    EXPECT_EQ(runHeft({"db", "check", db.string()}).exitCode, 0);
    fs::path out = dir / "recognized.json";
    auto r = runHeft({"rgbd-recognize", "--db", db.string(), "--sim-scene", "2", "--count", "3", "--set",
                      "rgbd_sim.objects=4", "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto d = readJson(out);
    ASSERT_GE(d["objects"].size(), 2u);
    int right = 0;
    for (const auto& o : d["objects"]) {
        EXPECT_EQ(o["position_m"].size(), 3u);
        if (!o["truth"].is_null() && !o["object"].is_null()) {
            std::string truth = o["truth"], name = o["object"];
            // thing k is simulated object k, named "box k" / "cylinder k ..."
            if (truth.find(std::string(" ") + name.back()) != std::string::npos) ++right;
        }
    }
    EXPECT_GE(right, 1) << d.dump(1);
}

TEST(CliRgbd, BadInputIsRefusedClearly) {
    fs::path dir = scratch("rgbd-bad");
    fs::path db = dir / "x.heftdb";
    // A cloud with no plane: a small cube of points.
    fs::path pcd = dir / "noplane.pcd";
    {
        std::ofstream f(pcd);
        f << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 8\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 8\nDATA ascii\n";
        for (int i = 0; i < 8; ++i) f << (i & 1) * 0.01 << ' ' << ((i >> 1) & 1) * 0.01 << ' ' << 1 + ((i >> 2) & 1) * 0.01 << '\n';
    }
    fs::path image = dir / "image.png";  // 8-bit colour: a fine camera image, not a TUM depth image
    cv::imwrite(image.string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 90, 160)));
    fs::path calib = dir / "calib.yml";
    {
        std::ofstream f(calib);
        f << "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
             "image_width: 640\nimage_height: 480\n";
    }
    auto r = runHeft({"rgbd-teach", "--db", db.string(), "--name", "x", "--cloud", pcd.string(), "--image",
                      image.string(), "--rgbd-calib", calib.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_FALSE(fs::exists(db)) << "nothing is stored from a bad capture";
    r = runHeft({"rgbd-teach", "--db", db.string(), "--name", "x", "--cloud", (dir / "missing.pcd").string(), "--image",
                 "x.png", "--rgbd-calib", calib.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("missing.pcd"), std::string::npos) << r.err;
    r = runHeft({"rgbd-teach", "--db", db.string(), "--name", "x", "--sim-object", "99"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("objects 0.."), std::string::npos) << r.err;
    r = runHeft({"rgbd-recognize", "--db", db.string(), "--sim-scene", "1", "--json", (dir / "o.json").string()});
    EXPECT_EQ(r.exitCode, 2);
    r = runHeft({"rgbd-teach", "--db", db.string(), "--name", "x", "--tum-rgb", image.string(), "--tum-depth",
                 image.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("16-bit"), std::string::npos) << r.err;

    // A table with a box on it, but the camera 5 m to the side (calibration T): the box's mask is
    // empty after projection.
    fs::path scene = dir / "table-and-box.pcd";
    {
        std::ofstream f(scene);
        f << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 10400\nHEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10400\nDATA ascii\n";
        for (int i = 0; i < 100; ++i)
            for (int j = 0; j < 100; ++j) f << -0.5 + 0.01 * i << ' ' << -0.5 + 0.01 * j << " 1\n";
        for (int i = 0; i < 20; ++i)
            for (int j = 0; j < 20; ++j) f << -0.05 + 0.005 * i << ' ' << -0.05 + 0.005 * j << " 0.9\n";
    }
    fs::path away = dir / "camera-away.yml";
    {
        std::ofstream f(away);
        f << "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
             "image_width: 640\nimage_height: 480\nT: !!opencv-matrix\n  rows: 3\n  cols: 1\n  dt: d\n  data: [5, 0, 0]\n";
    }
    r = runHeft({"rgbd-teach", "--db", db.string(), "--name", "x", "--cloud", scene.string(), "--image", image.string(),
                 "--rgbd-calib", away.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("mask is empty"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db)) << "nothing is stored from a capture with no usable object";
}
