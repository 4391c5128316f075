#include "core/error.h"
#include "core/teach/feature_store.h"
#include "teach_fixtures.h"
#include "test_support.h"

#include <gtest/gtest.h>

using namespace heft;

TEST(FeatureStore, RoundTrip) {
    auto dir = heft::test::scratchDir("store");
    std::string path = (dir / "db.yml").string();
    FeatureStore s;
    Snapshot snap;
    snap.number = 3;
    snap.frame = 15;
    snap.time_s = 1.5;
    SnapshotFeature f;
    f.feature.left = cv::KeyPoint(10.5f, 20.25f, 3.f, 45.f, 0.02f, 2);
    f.feature.xRight = 4.5f;
    f.feature.position_m = Eigen::Vector3d(0.1, -0.2, 0.9);
    f.label = FeatureLabel::Arm;
    f.trajectoryId = 77;
    snap.features = {f, f};
    snap.features[1].label = FeatureLabel::Object;
    snap.descriptors.push_back(heft::test::randomDescriptor(1));
    snap.descriptors.push_back(heft::test::randomDescriptor(2));
    s.arm = armFeaturesFrom({snap}, "test");
    s.objects.push_back({"mug", {snap}});
    s.save(path);

    FeatureStore r = FeatureStore::load(path);
    ASSERT_TRUE(r.arm);
    EXPECT_EQ(r.arm->descriptors.rows, 1);
    EXPECT_EQ(r.arm->groups, std::vector<int64_t>{77});
    ASSERT_EQ(r.objects.size(), 1u);
    const Snapshot& back = r.objects[0].snapshots[0];
    EXPECT_EQ(back.frame, 15);
    EXPECT_EQ(back.features[1].label, FeatureLabel::Object);
    EXPECT_FLOAT_EQ(back.features[0].feature.left.pt.y, 20.25f);
    EXPECT_NEAR(back.features[0].feature.position_m.z(), 0.9, 1e-12);
    EXPECT_EQ(cv::norm(back.descriptors, snap.descriptors), 0.0);
}

TEST(FeatureStore, AMissingFileIsEmptyAndAForeignOneIsRefusedUntouched) {
    auto dir = heft::test::scratchDir("store-bad");
    EXPECT_FALSE(FeatureStore::load((dir / "none.yml").string()).arm);
    auto foreign = dir / "notes.txt";
    heft::test::writeText(foreign, "shopping list\n");
    EXPECT_THROW(FeatureStore::load(foreign.string()), Error);
    std::ifstream in(foreign);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "shopping list");
}
