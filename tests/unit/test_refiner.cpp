#include "core/error.h"
#include "core/teach/refiner.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>

using namespace heft;
using heft::test::descriptorAt;
using heft::test::randomDescriptor;

namespace {

Snapshot snapshot(const std::vector<cv::Mat>& descriptors) {
    Snapshot s;
    for (const auto& d : descriptors) {
        SnapshotFeature f;
        f.label = FeatureLabel::Object;
        s.features.push_back(f);
        s.descriptors.push_back(d);
    }
    return s;
}

}  // namespace

TEST(Refiner, AFeatureCommonToTwoObjectsIsMarkedArm) {
    cv::Mat marker = randomDescriptor(100);
    std::vector<TaughtObject> objects = {
        {"a", {snapshot({randomDescriptor(1), randomDescriptor(2), descriptorAt(marker, 40, 3)})}},
        {"b", {snapshot({randomDescriptor(4), randomDescriptor(5), descriptorAt(marker, 40, 6)})}}};
    RefineParams p;
    RefineReport r = refineAcrossObjects(objects, p);
    EXPECT_EQ(r.marked, 2u);
    for (const auto& o : objects) {
        EXPECT_EQ(o.snapshots[0].features[0].label, FeatureLabel::Object);
        EXPECT_EQ(o.snapshots[0].features[1].label, FeatureLabel::Object);
        EXPECT_EQ(o.snapshots[0].features[2].label, FeatureLabel::Arm);
        EXPECT_TRUE(o.snapshots[0].features[2].refinedAway);
    }
}

TEST(Refiner, TheStrictVariantNeedsSeveralObjects) {
    cv::Mat shared = randomDescriptor(100);
    std::vector<TaughtObject> objects = {{"a", {snapshot({randomDescriptor(1), descriptorAt(shared, 30, 2)})}},
                                         {"b", {snapshot({randomDescriptor(3), descriptorAt(shared, 30, 4)})}},
                                         {"c", {snapshot({randomDescriptor(5), randomDescriptor(6)})}}};
    RefineParams p;
    p.min_objects = 2;
    EXPECT_EQ(refineAcrossObjects(objects, p).marked, 0u);
    p.min_objects = 1;
    EXPECT_EQ(refineAcrossObjects(objects, p).marked, 2u);
}

TEST(Refiner, SamplingLimitsTheComparisons) {
    std::vector<TaughtObject> objects(3);
    for (int o = 0; o < 3; ++o)
        for (int s = 0; s < 4; ++s)
            objects[size_t(o)].snapshots.push_back(snapshot({randomDescriptor(unsigned(o * 10 + s)), randomDescriptor(unsigned(o * 10 + s + 500))}));
    RefineParams p;
    p.sampled_snapshots = 3;
    EXPECT_EQ(refineAcrossObjects(objects, p).compared, size_t(12 * 3));
    p.sampled_snapshots = 0;  // all 8 snapshots of the other objects
    EXPECT_EQ(refineAcrossObjects(objects, p).compared, size_t(12 * 8));
}

TEST(Refiner, BadParametersAreRefused) {
    std::vector<TaughtObject> none;
    RefineParams p;
    p.ratio = 1.5;
    EXPECT_THROW(refineAcrossObjects(none, p), Error);
}

TEST(Refiner, AChanceRatioMatchFarAwayIsNotACommonFeature) {
    cv::Mat q = randomDescriptor(1);
    // b's nearest is 300 away, its second 420: ratio 0.71, but 300 is beyond the tracker's 250.
    std::vector<TaughtObject> objects = {{"a", {snapshot({q, randomDescriptor(2)})}},
                                         {"b", {snapshot({descriptorAt(q, 300, 3), descriptorAt(q, 420, 4)})}}};
    RefineParams p;
    std::vector<TaughtObject> copy = objects;
    refineAcrossObjects(copy, p);
    EXPECT_FALSE(copy[0].snapshots[0].features[0].refinedAway);
    p.max_distance = 0;  // the paper's ratio alone
    copy = objects;
    refineAcrossObjects(copy, p);
    EXPECT_TRUE(copy[0].snapshots[0].features[0].refinedAway);
}
