// The teaching feature region (issue 21): a box around the gripper projected into both images of a
// known calibration, SIFT on a part of the image, and the engine's use of both.
#include "core/error.h"
#include "core/sift_features.h"
#include "core/teach/feature_region.h"
#include "core/teach/teaching_engine.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <random>

using namespace heft;

namespace {

// 640x480, f = 500 px, principal point in the middle, 12 cm baseline: the simulated Bumblebee2.
StereoCalibration bumblebee() { return StereoCalibration::rectified({640, 480}, 500, 500, 319.5, 239.5, 0.12); }

Eigen::AlignedBox3d box(Eigen::Vector3d min, Eigen::Vector3d max) { return Eigen::AlignedBox3d(min, max); }

// Blobs of several sizes on a smooth background: corners and blobs for SIFT everywhere.
cv::Mat texturedImage() {
    cv::Mat img(480, 640, CV_8UC1, cv::Scalar(128));
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> x(0, 639), y(0, 479), r(2, 12), g(0, 255);
    for (int k = 0; k < 900; ++k) cv::circle(img, {x(rng), y(rng)}, r(rng), cv::Scalar(g(rng)), cv::FILLED);
    cv::GaussianBlur(img, img, {0, 0}, 1.0);
    return img;
}

}  // namespace

TEST(FeatureRegion, ABoxInFrontProjectsToTheRectanglesOfItsCorners) {
    // x in [-0.1, 0.1], y in [-0.05, 0.05], z in [0.5, 1.0] m. Left: u = 500 x / z + 319.5 spans
    // 219.5 .. 419.5, v = 500 y / z + 239.5 spans 189.5 .. 289.5. Right: u = 500 (x - 0.12) / z +
    // 319.5 spans 99.5 .. 309.5. Integer rectangles hold every projection.
    auto r = projectBox(bumblebee(), box({-0.1, -0.05, 0.5}, {0.1, 0.05, 1.0}), 0);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->left, cv::Rect(219, 189, 202, 102));
    EXPECT_EQ(r->right, cv::Rect(99, 189, 212, 102));
}

TEST(FeatureRegion, TheMarginGrowsEachSideAndTheImageClips) {
    auto r = projectBox(bumblebee(), box({-0.1, -0.05, 0.5}, {0.1, 0.05, 1.0}), 24);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->left, cv::Rect(219 - 24, 189 - 24, 202 + 48, 102 + 48));
    EXPECT_EQ(r->right, cv::Rect(99 - 24, 189 - 24, 212 + 48, 102 + 48));
    // x from -0.4 m at 0.5 m: the left image's u from -80.5, clipped to the image's edge.
    auto clipped = projectBox(bumblebee(), box({-0.4, -0.05, 0.5}, {0.0, 0.05, 0.6}), 24);
    ASSERT_TRUE(clipped);
    EXPECT_EQ(clipped->left.x, 0);
    EXPECT_EQ(clipped->left.br().x, 319 + 1 + 24 + 1);
}

TEST(FeatureRegion, EveryPointOfTheBoxProjectsInsideBothRectangles) {
    const StereoCalibration c = bumblebee();
    const Eigen::AlignedBox3d b = box({-0.3, -0.2, 0.4}, {0.05, 0.1, 0.9});
    auto r = projectBox(c, b, 0);
    ASSERT_TRUE(r);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 2000; ++k) {
        Eigen::Vector3d p = b.min() + (b.max() - b.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
        cv::Point2f left(float(c.fx() * p.x() / p.z() + c.cxLeft()), float(c.fy() * p.y() / p.z() + c.cy()));
        cv::Point2f right(float(c.fx() * (p.x() - c.baseline_m()) / p.z() + c.cxRight()), left.y);
        cv::Rect2f image(0, 0, 640, 480);
        if (image.contains(left)) {
            EXPECT_TRUE(cv::Rect2f(r->left).contains(left)) << p.transpose();
        }
        if (image.contains(right)) {
            EXPECT_TRUE(cv::Rect2f(r->right).contains(right)) << p.transpose();
        }
    }
}

TEST(FeatureRegion, ABoxReachingBehindTheCameraMeansTheWholeImage) {
    EXPECT_FALSE(projectBox(bumblebee(), box({-0.1, -0.1, -0.2}, {0.1, 0.1, 0.5}), 0));
}

TEST(FeatureRegion, ABoxOutOfViewGivesEmptyRectangles) {
    auto r = projectBox(bumblebee(), box({3.0, -0.1, 0.5}, {3.2, 0.1, 0.6}), 8);
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->left.empty());
    EXPECT_TRUE(r->right.empty());
}

TEST(FeatureRegion, TheGripperBoxGrowsWithSpeedTimesLatencyAndFollowsTheCameraPose) {
    RegionParams p;
    p.reach_m = 0.1, p.latency_s = 0.3, p.margin_px = 0;
    // The camera 1 m behind the world origin looking along world +z: a gripper at the origin is
    // 1 m in front of it, its box (half size 0.1 + 0.1 m/s x 0.3 s = 0.13 m) centred in the image.
    Eigen::Isometry3d worldFromCamera = Eigen::Isometry3d::Identity();
    worldFromCamera.translation() = Eigen::Vector3d(0, 0, -1);
    auto r = gripperRegions(p, bumblebee(), worldFromCamera, Eigen::Vector3d::Zero(), 0.1);
    auto expected = projectBox(bumblebee(), box({-0.13, -0.13, 0.87}, {0.13, 0.13, 1.13}), 0);
    ASSERT_TRUE(r && expected);
    EXPECT_EQ(r->left, expected->left);
    EXPECT_EQ(r->right, expected->right);
    auto still = gripperRegions(p, bumblebee(), worldFromCamera, Eigen::Vector3d::Zero(), 0.0);
    EXPECT_LT(still->left.area(), r->left.area());
}

TEST(FeatureRegion, SiftInARegionFindsTheWholeImagesKeypointsThereInWholeImagePixels) {
    const cv::Mat img = texturedImage();
    SiftExtractor sift;
    ImageFeatures whole = sift.extract(img);
    const cv::Rect region(200, 150, 260, 200);
    ImageFeatures part = sift.extract(img, &region);
    ASSERT_GT(part.keypoints.size(), 50u);
    for (const auto& k : part.keypoints) EXPECT_TRUE(cv::Rect2f(region).contains(k.pt)) << k.pt;
    // Away from the region's edge the same keypoints, at the same pixels, with the same descriptors.
    const cv::Rect inner(region.x + 40, region.y + 40, region.width - 80, region.height - 80);
    int inside = 0, found = 0;
    for (const auto& k : whole.keypoints) {
        if (!inner.contains(cv::Point(k.pt))) continue;
        ++inside;
        for (size_t j = 0; j < part.keypoints.size(); ++j)
            if (cv::norm(part.keypoints[j].pt - k.pt) < 0.05 && std::abs(part.keypoints[j].angle - k.angle) < 0.5) {
                ++found;
                break;
            }
    }
    ASSERT_GT(inside, 20);
    EXPECT_GE(found, inside * 95 / 100) << found << " of " << inside;
}

// Issue 38: a small picture (a 198 px shop-site image) upsampled before SIFT gives more features,
// in its own pixels; the same picture below the size is untouched.
TEST(FeatureRegion, ASmallImageIsUpsampledBeforeSiftAndItsKeypointsMappedBack) {
    cv::Mat small;
    cv::resize(texturedImage(), small, cv::Size(200, 150), 0, 0, cv::INTER_AREA);
    SiftParams p;
    ImageFeatures plain = SiftExtractor(p).extract(small);
    p.min_image_side = 400;
    ImageFeatures up = SiftExtractor(p).extract(small);
    EXPECT_DOUBLE_EQ(up.pixelScale, 0.5);
    EXPECT_GT(up.keypoints.size(), plain.keypoints.size());
    for (const auto& k : up.keypoints) EXPECT_TRUE(cv::Rect2f(-1, -1, 202, 152).contains(k.pt)) << k.pt;
    p.min_image_side = 150;  // already larger: as it is
    EXPECT_EQ(SiftExtractor(p).extract(small).keypoints.size(), plain.keypoints.size());
    p.min_image_side = 2000, p.max_image_side = 1600;
    EXPECT_THROW(p.validate(), Error);
}

TEST(FeatureRegion, SiftInARegionTooSmallOrOutsideTheImageFindsNothing) {
    const cv::Mat img = texturedImage();
    SiftExtractor sift;
    const cv::Rect tiny(100, 100, 8, 8), outside(700, 10, 50, 50), empty;
    EXPECT_TRUE(sift.extract(img, &tiny).keypoints.empty());
    EXPECT_TRUE(sift.extract(img, &outside).keypoints.empty());
    EXPECT_TRUE(sift.extract(img, &empty).keypoints.empty());
    EXPECT_EQ(sift.extract(img, &empty).descriptors.cols, 128);
}

TEST(FeatureRegion, TheEngineDetectsAroundTheReportedGripperOnlyWhenThePoseIsKnown) {
    SessionSetup s;
    s.kind = SessionKind::ArmTraining;
    s.calibration = bumblebee();
    s.frameRate_hz = 15;
    s.commandedSpeed_mps = 0.1;
    s.worldFromCamera = Eigen::Isometry3d::Identity();
    StereoFrame f;
    f.left = texturedImage();
    f.right = f.left.clone();
    TeachParams params;
    {
        TeachingEngine engine(params, s);
        auto whole = engine.process(f);
        EXPECT_FALSE(whole->regions) << "no arm pose: the whole image";
        f.index = 1, f.time_s = 1.0 / 15;
        f.arm = ArmState{f.time_s, Eigen::Vector3d(0, 0, 0.8), Eigen::Quaterniond::Identity(), true};
        auto r = engine.process(f);
        ASSERT_TRUE(r->regions);
        const cv::Rect& left = r->regions->left;
        EXPECT_GT(left.area(), 0);
        EXPECT_LT(left.area(), 640 * 480 / 2);
        EXPECT_TRUE(left.contains({320, 240}));
        EXPECT_GT(r->leftFeatures, 0u);
        EXPECT_LT(r->leftFeatures, whole->leftFeatures);
    }
    params.region.mode = "image";
    TeachingEngine paper(params, s);
    EXPECT_FALSE(paper.process(f)->regions) << "region.mode=image: the paper's whole image";
}
