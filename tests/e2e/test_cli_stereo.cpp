// stereo-match on real pairs, end to end through the `heft` executable.
#include "cli_runner.h"

#include <gtest/gtest.h>

using namespace heft::test;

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
