// The Figure 4 study pairs a held object's features across frames by the truth alone.
#include "core/calibration.h"
#include "core/error.h"
#include "core/eval/track_drift.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>

using namespace heft;
using heft::test::descriptorAt;
using heft::test::randomDescriptor;

namespace {

constexpr uint16_t kHeld = 5, kWall = 1;
const std::vector<Surface> kSurfaces{{kWall, SurfaceClass::Background, "wall"}, {kHeld, SurfaceClass::HeldObject, "held"}};

// 640x480 at 0.7 m; the held object covers x in [100, 400), the wall the rest.
GroundTruth truth() {
    cv::Mat labels(480, 640, CV_16U, cv::Scalar(kWall)), depth(480, 640, CV_32F, cv::Scalar(0.7f));
    labels(cv::Rect(100, 0, 300, 480)).setTo(kHeld);
    return GroundTruth(labels, depth);
}

StereoFeature at(float x, float y, float angle) {
    StereoFeature f;
    f.left = cv::KeyPoint(x, y, 4.f, angle);
    return f;
}

}  // namespace

TEST(TrackDrift, PairsTheSamePointOfTheHeldObjectAcrossFrames) {
    auto calib = StereoCalibration::rectified({640, 480}, 500, 500, 320, 240, 0.12);
    GroundTruth gt = truth();
    eval::TrackDrift drift(2);
    cv::Mat a = randomDescriptor(1), wall = randomDescriptor(2);

    StereoFeatureSet f0;
    f0.features = {at(200, 240, 30), at(500, 240, 0)};  // a point of the object, one of the wall
    f0.descriptors.push_back(a);
    f0.descriptors.push_back(wall);
    drift.addFrame(f0, gt, kSurfaces, calib, {0, 0, 0.7});

    // The gripper moved 1 cm right: the object's point is 500 x 0.01 / 0.7 = 7.14 px further right.
    // A sibling at the old pixel (now another point of the object) must not be taken for it.
    StereoFeatureSet f1;
    f1.features = {at(200 + 500 * 0.01f / 0.7f, 240, 33), at(200, 240, 30), at(500, 240, 0)};
    f1.descriptors.push_back(descriptorAt(a, 80, 3));
    f1.descriptors.push_back(a.clone());
    f1.descriptors.push_back(wall.clone());
    drift.addFrame(f1, gt, kSurfaces, calib, {0.01, 0, 0.7});

    ASSERT_EQ(drift.maxGap(), 2);
    ASSERT_EQ(drift.descriptorDistances()[0].size(), 1u);
    EXPECT_NEAR(drift.descriptorDistances()[0][0], 80, 0.5);
    EXPECT_NEAR(drift.orientationDifferences()[0][0], 3, 1e-4);
    EXPECT_TRUE(drift.descriptorDistances()[1].empty());  // no frame two frames back yet
    EXPECT_EQ(drift.heldFeatures(), 3u);                  // the wall's features are not the object's
    EXPECT_THROW(eval::TrackDrift(0), Error);
}
