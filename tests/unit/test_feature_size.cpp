// The physical size of a feature, with each snapshot's focal length read off its own features.
#include "core/recog/feature_size.h"
#include "core/recog/stereo_scene.h"

#include <gtest/gtest.h>

using namespace heft;

TEST(FeatureSize, FocalLengthIsReadOffEachSnapshot) {
    db::ObjectFeatureSet set;
    // Snapshot 1 by a camera of focal 600 px, snapshot 2 by one of 400 px; sizes 10 px.
    const double focal[2] = {600, 400};
    for (int view = 0; view < 2; ++view)
        for (int k = 0; k < 5; ++k) {
            Eigen::Vector3f p(-0.1f + 0.05f * float(k), 0.02f * float(k), 0.5f + 0.1f * float(k));
            set.snapshotOf.push_back(view + 1), set.objectOf.push_back(0), set.pointOf.push_back(k);
            set.positions_m.push_back(p);
            set.keypoints.emplace_back(float(320 + focal[view] * p.x() / p.z()), float(240 + focal[view] * p.y() / p.z()));
            set.sizes_px.push_back(10.f);
        }
    std::vector<float> s = physicalSizes(set);
    ASSERT_EQ(s.size(), 10u);
    for (int k = 0; k < 5; ++k) {
        EXPECT_NEAR(s[size_t(k)], 10 * (0.5 + 0.1 * k) / 600, 1e-6) << k;
        EXPECT_NEAR(s[size_t(5 + k)], 10 * (0.5 + 0.1 * k) / 400, 1e-6) << k;
    }
}

TEST(FeatureSize, UnknownWhereThereIsNoDepthOrTooLittleSpread) {
    EXPECT_EQ(physicalSize(10, NAN, 500), 0.f);
    EXPECT_EQ(physicalSize(0, 1, 500), 0.f);
    EXPECT_FLOAT_EQ(physicalSize(10, 1, 500), 0.02f);
    db::ObjectFeatureSet set;
    set.snapshotOf = {1, 2, 2};
    set.objectOf = {0, 0, 0};
    set.positions_m = {{0.1f, 0, 1}, {NAN, NAN, NAN}, {0.1f, 0, 1}};
    set.keypoints = {{370, 240}, {10, 10}, {370, 240}};
    set.sizes_px = {5, 5, 5};
    for (float v : physicalSizes(set)) EXPECT_EQ(v, 0.f);  // one feature each: no focal length
    set.sizes_px.clear();
    EXPECT_EQ(physicalSizes(set), std::vector<float>(3, 0.f));  // no sizes stored
}

// A stereo frame as recognition sees it: every feature with its physical size, so the size check
// works the same in `heft recognize`, the test sets and the live view.
TEST(FeatureSize, StereoSceneCarriesEachFeaturesPhysicalSize) {
    StereoFeatureSet set;
    for (int k = 0; k < 3; ++k) {
        StereoFeature f;
        f.left = cv::KeyPoint(100.f + 10.f * float(k), 50.f, 4.f + float(k));
        f.position_m = Eigen::Vector3d(0, 0, 0.5 + 0.25 * k);
        set.features.push_back(f);
    }
    set.descriptors = cv::Mat::zeros(3, 128, CV_32F);
    SceneFeatures scene = stereoScene(set, 500, {640, 480});
    ASSERT_EQ(scene.sizes_m.size(), 3u);
    ASSERT_EQ(scene.positions_m.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(scene.sizes_m[size_t(k)], (4 + k) * (0.5 + 0.25 * k) / 500, 1e-7);
    EXPECT_EQ(scene.imageSize, cv::Size(640, 480));
}
