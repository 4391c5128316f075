// The network rig: `heft sim-serve` in its own process serves the simulated arm over heft-arm/1
// and its stereo camera as MJPEG over HTTP; `heft record` and `heft calibrate-hand-eye` use them
// as they would real devices (OpenCV's FFmpeg back end opens the stream), over TCP.
#include "cli_runner.h"
#include "sim_serve_fixture.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <fstream>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<double>> armRows(const fs::path& recording) {
    std::ifstream in(recording / "frames.csv");
    std::string line;
    std::getline(in, line);  // header
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::stringstream ss(line);
        for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

const std::vector<std::string> kBoardCentre = {"--centre", "0,-0.35,0.33"};  // the teaching path's centre, in view

}  // namespace

TEST(NetworkRig, TheServedCameraAndArmRecordLikeRealDevices) {
    SimServeProcess rig({"--latency-ms", "40"});
    ASSERT_TRUE(rig.ready()) << rig.output() << rig.log();
    EXPECT_EQ(rig.camera.rfind("stream:http://127.0.0.1:", 0), 0u) << rig.camera;
    EXPECT_EQ(rig.arm.rfind("jsonl:127.0.0.1:", 0), 0u) << rig.arm;
    fs::path rec = scratch("network-rig-record") / "rec";
    auto r = runHeft({"record", "--source", rig.camera, "--calib", rig.calib, "--arm", rig.arm, "--square", "0.1",
                      "--centre", "0,-0.35,0.33", "--speed", "0.1", "--frames", "20", "--out", rec.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto rows = armRows(rec);
    ASSERT_EQ(rows.size(), 20u);
    // Frames at the camera's 15 Hz, the arm moving along the square's first side.
    double span = rows.back()[1] - rows.front()[1];
    EXPECT_NEAR(span / 19, 1.0 / 15, 0.01) << "mean frame interval";
    EXPECT_GT(rows.back()[2] - rows.front()[2], 0.05) << "the gripper moved along x";
    cv::Mat left = cv::imread((rec / "left" / "000005.png").string());
    EXPECT_EQ(left.size(), cv::Size(640, 480));
    EXPECT_EQ(rig.stop(), 0) << "SIGTERM ends sim-serve cleanly\n" << rig.log();
    EXPECT_NE(rig.log().find("frames rendered"), std::string::npos) << rig.log();
}

TEST(NetworkRig, HandEyeCalibrationFindsTheCameraWithinTruth) {
    SimServeProcess rig({"--set", "sim.object=board"});
    ASSERT_TRUE(rig.ready()) << rig.output() << rig.log();
    fs::path dir = scratch("network-rig-hand-eye");
    fs::remove_all(dir / "samples");
    std::vector<std::string> args = {"calibrate-hand-eye", "--arm", rig.arm, "--source", rig.camera, "--calib", rig.calib,
                                     "--out", (dir / "hand_eye.yml").string(), "--json", (dir / "he.json").string(),
                                     "--record", (dir / "samples").string()};
    args.insert(args.end(), kBoardCentre.begin(), kBoardCentre.end());
    auto r = runHeft(args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(dir / "he.json");
    EXPECT_LT(j["truth_error_mm"].get<double>(), 2.0) << j.dump(1);
    EXPECT_LT(j["truth_error_deg"].get<double>(), 0.3) << j.dump(1);
    EXPECT_GE(j["poses_used"].get<int>(), 10);
    EXPECT_EQ(j["poses_used"].get<int>() + j["poses_skipped"].get<int>(), 15);
    ASSERT_EQ(j["poses"].size(), 15u) << "a residual line per pose";
    for (const auto& p : j["poses"]) {
        if (!p["used"].get<bool>()) continue;
        EXPECT_LT(p["residual_mm"].get<double>(), 2.0) << p.dump();
    }
    EXPECT_GE(j["methods"].size(), 5u) << "OpenCV's methods compared";
    EXPECT_TRUE(fs::exists(dir / "hand_eye.yml"));

    // Offline from the recorded samples: the same camera pose. One sample's left image blanked:
    // that pose is skipped, counted and named.
    fs::remove(dir / "offline.json");
    r = runHeft({"calibrate-hand-eye", "--recording", (dir / "samples").string(), "--out", (dir / "offline.yml").string(),
                 "--json", (dir / "offline.json").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto off = readJson(dir / "offline.json");
    for (int row = 0; row < 3; ++row)
        EXPECT_NEAR(off["base_from_camera"][row][3].get<double>(), j["base_from_camera"][row][3].get<double>(), 1e-6);
    std::vector<fs::path> images;
    for (const auto& e : fs::directory_iterator(dir / "samples" / "left")) images.push_back(e.path());
    std::sort(images.begin(), images.end());
    ASSERT_EQ(images.size(), 15u) << "a recorded sample per pose";
    cv::Mat left = cv::imread(images[3].string());
    ASSERT_FALSE(left.empty());
    left.setTo(cv::Scalar(128, 128, 128));
    cv::imwrite(images[3].string(), left);
    r = runHeft({"calibrate-hand-eye", "--recording", (dir / "samples").string(), "--out", (dir / "offline.yml").string(),
                 "--json", (dir / "offline.json").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    off = readJson(dir / "offline.json");
    EXPECT_EQ(off["poses_skipped"].get<int>(), j["poses_skipped"].get<int>() + 1);
    bool named = false;
    for (const auto& p : off["poses"])
        named = named || (!p["used"].get<bool>() && p["skipped"].get<std::string>().find("not seen") != std::string::npos);
    EXPECT_TRUE(named) << off["poses"].dump(1);
}

TEST(NetworkRig, ADegeneratePoseSetIsRefusedBeforeTheArmMoves) {
    SimServeProcess rig({"--set", "sim.object=board"});
    ASSERT_TRUE(rig.ready()) << rig.output() << rig.log();
    fs::path dir = scratch("network-rig-degenerate");
    for (auto [axes, says] : {std::pair{"none", "pure translations"}, std::pair{"z", "one axis"}}) {
        fs::remove(dir / "he.yml");
        std::vector<std::string> args = {"calibrate-hand-eye", "--arm", rig.arm, "--source", rig.camera, "--calib", rig.calib,
                                         "--rotate-about", axes, "--out", (dir / "he.yml").string()};
        args.insert(args.end(), kBoardCentre.begin(), kBoardCentre.end());
        auto r = runHeft(args);
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "he.yml"));
    }
    EXPECT_EQ(rig.log().find("move through"), std::string::npos) << "nothing may move:\n" << rig.log();
}
