// stereo-match on real pairs, end to end through the `heft` executable.
#include "cli_runner.h"

#include <gtest/gtest.h>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {
nlohmann::json matchMiddlebury(const std::string& mode) {
    auto d = shared("stereo/middlebury-motorcycle");
    auto out = scratch("mb") / "m.json";
    auto r = runHeft({"stereo-match", "--calib", (d / "calib.txt").string(), "--left", (d / "im0.png").string(),
                      "--right", (d / "im1.png").string(), "--mode", mode, "--gt-disparity",
                      (d / "disp0GT.pfm").string(), "--json", out.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readJson(out);
}
}  // namespace

TEST(CliStereoMatch, MiddleburyPaperModeReproducesTheQuickCheck) {
    HEFT_SKIP_WITHOUT("stereo/middlebury-motorcycle/disp0GT.pfm");
    auto j = matchMiddlebury("paper");
    int count = j["count"];
    double rate = j["evaluation"]["incorrect_rate"];
    EXPECT_GT(count, 900);
    EXPECT_LT(count, 1200);
    EXPECT_GT(rate, 0.05);  // the paper's thresholds do far worse than its 1.3% here
    EXPECT_LT(rate, 0.09);
    ASSERT_EQ(j["features"].size(), size_t(count));
    for (const char* k : {"xl", "yl", "xr", "yr", "X", "Y", "Z", "angle", "size"})
        EXPECT_TRUE(j["features"][0].contains(k)) << k;
    EXPECT_TRUE(j["timings_ms"].contains("match"));
}

TEST(CliStereoMatch, MiddleburyImprovedModeIsCleanAndKeepsMostFeatures) {
    HEFT_SKIP_WITHOUT("stereo/middlebury-motorcycle/disp0GT.pfm");
    auto paper = matchMiddlebury("paper");
    auto improved = matchMiddlebury("improved");
    EXPECT_LE(improved["evaluation"]["incorrect_rate"].get<double>(), 0.03);
    EXPECT_GE(improved["count"].get<double>(), 0.85 * paper["count"].get<double>());
}

TEST(CliStereoMatch, EurocRawPairIsRectifiedOnLoad) {
    HEFT_SKIP_WITHOUT("stereo/euroc-micro/mav0/cam0/data.csv");
    auto m = shared("stereo/euroc-micro/mav0");
    std::string frame = "1403715273262142976.png";
    auto out = scratch("euroc") / "e.json";
    auto r = runHeft({"stereo-match", "--calib", m.string(), "--left", (m / "cam0/data" / frame).string(), "--right",
                      (m / "cam1/data" / frame).string(), "--json", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(out);
    EXPECT_TRUE(j["calibration"]["rectified_on_load"].get<bool>());
    EXPECT_GT(j["count"].get<int>(), 50);
    // A static room 1-10 m away: every triangulated point lies in front of the rig.
    for (const auto& f : j["features"]) EXPECT_GT(f["Z"].get<double>(), 0.2);
}

// heft calibrate on OpenCV's chessboard pairs (real images): every pair found, stereo RMS under
// 0.5 px, the left focal length within 1% of OpenCV's own left_intrinsics.yml (535.9 px); the file
// loads as a calibration, ROS camera_info is written; a bad board size is refused.
TEST(CliCalibrate, OpenCvChessboardPairs) {
    auto data = shared("stereo/opencv-chessboard");
    if (!fs::exists(data / "stereo_calib.xml")) GTEST_SKIP() << "../shared/data/stereo/opencv-chessboard is absent";
    auto dir = scratch("calibrate");
    auto r = runHeft({"calibrate", "--images", (data / "stereo_calib.xml").string(), "--board", "9x6", "--square", "0.025",
                      "--out", (dir / "calib.yml").string(), "--json", (dir / "calib.json").string(), "--ros",
                      (dir / "ros").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(dir / "calib.json");
    EXPECT_EQ(j["pairs_found"], 13);
    EXPECT_EQ(j["pairs_used"], 13);
    EXPECT_LT(j["rms"].get<double>(), 0.5);
    EXPECT_NEAR(j["left"]["fx"].get<double>(), 535.9157, 0.01 * 535.9157);
    EXPECT_NEAR(j["left"]["fy"].get<double>(), 535.9157, 0.01 * 535.9157);
    EXPECT_GT(j["baseline"].get<double>(), 0.02);
    EXPECT_TRUE(fs::exists(dir / "ros/left.yaml") && fs::exists(dir / "ros/right.yaml"));
    // The same folder without the list pairs leftNN/rightNN by name.
    auto f = runHeft({"calibrate", "--images", data.string(), "--out", (dir / "calib2.yml").string(), "--json",
                      (dir / "calib2.json").string()});
    ASSERT_EQ(f.exitCode, 0) << f.err;
    EXPECT_EQ(readJson(dir / "calib2.json")["pairs_found"], 13);
    auto bad = runHeft({"calibrate", "--images", (data / "stereo_calib.xml").string(), "--board", "nine", "--out",
                        (dir / "bad.yml").string()});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("--board"), std::string::npos) << bad.err;
}
