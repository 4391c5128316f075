#include "core/eval/ground_truth_key.h"
#include "core/eval/scorer.h"
#include "core/ground_truth.h"
#include "core/error.h"
#include "test_support.h"

#include <opencv2/imgcodecs.hpp>

#include <type_traits>

using namespace heft;

// Algorithm stages cannot make the key, so they cannot read ground truth.
static_assert(!std::is_default_constructible_v<eval::GroundTruthKey>);

TEST(GroundTruth, SaveLoadKeepsLabelsAndDepthToATenthOfAMillimetre) {
    cv::Mat labels(48, 64, CV_16UC1, cv::Scalar(3)), depth(48, 64, CV_32FC1, cv::Scalar(1.23456f));
    labels.at<uint16_t>(10, 10) = 42;
    depth.at<float>(5, 5) = 0.f;
    auto dir = test::scratchDir("gt");
    GroundTruth(labels, depth).save((dir / "l.png").string(), (dir / "d.png").string());
    auto back = GroundTruth::load((dir / "l.png").string(), (dir / "d.png").string());
    EXPECT_EQ(eval::Scorer::surfaceAt(back, {10, 10}), 42);
    EXPECT_EQ(eval::Scorer::surfaceAt(back, {11, 10}), 3);
    EXPECT_EQ(eval::Scorer::surfaceAt(back, {-5, 10}), 0);

    StereoFeatureSet set;
    StereoFeature f;
    f.left.pt = {20, 20};
    auto calib = StereoCalibration::rectified({64, 48}, 500, 500, 31.5, 23.5, 0.12);
    double trueD = calib.disparityAtDepth(1.23456);
    f.xRight = float(20 - trueD - 1.5);  // 1.5 px off: correct under the 2 px rule
    f.position_m = calib.triangulate(20, 20, f.xRight);
    set.features.push_back(f);
    f.xRight = float(20 - trueD - 2.5);  // 2.5 px off: incorrect
    set.features.push_back(f);
    f.left.pt = {5, 5};                  // no depth there: unscored
    set.features.push_back(f);
    auto score = eval::Scorer::scoreStereo(set, back, calib);
    EXPECT_EQ(score.features, 3u);
    EXPECT_EQ(score.scored, 2u);
    EXPECT_EQ(score.incorrect, 1u);
}

TEST(GroundTruth, LoadRefusesWrongImages) {
    auto dir = test::scratchDir("gtbad");
    EXPECT_THROW(GroundTruth::load((dir / "none.png").string(), (dir / "none.png").string()), Error);
    cv::Mat rgb(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
    cv::imwrite((dir / "rgb.png").string(), rgb);
    EXPECT_THROW(GroundTruth::load((dir / "rgb.png").string(), (dir / "rgb.png").string()), Error);
}

TEST(GroundTruth, SurfaceClassNames) {
    EXPECT_STREQ(surfaceClassName(SurfaceClass::HeldObject), "held_object");
    EXPECT_EQ(surfaceClassFromName("distractor"), SurfaceClass::Distractor);
    EXPECT_THROW(surfaceClassFromName("nonsense"), Error);
}
