#include "core/error.h"
#include "core/teach/arm_database.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>

using namespace heft;
using heft::test::descriptorAt;
using heft::test::randomDescriptor;

namespace {

// A database of two features more than arm.same_point_distance apart (two distinct points); a
// query at distance 400 from the first and at 400 / ratio from the second.
struct TwoFeatures {
    cv::Mat db, query;
    TwoFeatures(float ratio) {
        cv::Mat a = randomDescriptor(1);
        // A query 400 from a along `dir`, b along a direction orthogonal to it.
        cv::Mat dir = randomDescriptor(2) - a;
        dir /= cv::norm(dir);
        cv::Mat other = randomDescriptor(3) - a;
        other -= dir * other.dot(dir);
        other /= cv::norm(other);
        query = a + dir * 400.0;
        double want = 400.0 / ratio;
        // |q - b|^2 = |400 dir - t other|^2 = 400^2 + t^2
        double t = std::sqrt(want * want - 400.0 * 400.0);
        cv::Mat b = a + other * t;
        db.push_back(a);
        db.push_back(b);
    }
};

}  // namespace

TEST(ArmDatabase, LowesRatioSeparatesArmFeatures) {
    ArmParams ratioOnly;
    ratioOnly.max_distance = 0;  // the paper's test alone; the query is 400 from its nearest
    for (float ratio : {0.79f, 0.81f}) {
        TwoFeatures f(ratio);
        ArmDatabase arm(f.db, {}, ratioOnly);
        auto m = arm.match(f.query);
        ASSERT_EQ(m.size(), 1u);
        EXPECT_NEAR(m[0].ratio, ratio, 1e-3);
        EXPECT_EQ(m[0].nearest, 0);
        EXPECT_EQ(arm.isArm(m[0]), ratio < 0.8f) << ratio;
    }
}

TEST(ArmDatabase, CopiesOfOnePointDoNotCountAsTheSecondNearest) {
    TwoFeatures f(0.5f);
    cv::Mat db = f.db.clone();
    ArmParams ratioOnly;
    ratioOnly.max_distance = 0;
    // A second copy of the nearest point (a later training snapshot of it), slightly different.
    db.push_back(cv::Mat(descriptorAt(f.db.row(0), 10, 9)));
    ArmDatabase grouped(db, {7, 8, 7}, ratioOnly);
    EXPECT_TRUE(grouped.isArm(grouped.match(f.query)[0]));
    EXPECT_EQ(grouped.points(), 2u);
    // Without trajectory ids the copy is still found by its descriptor...
    ArmDatabase byDescriptor(db, {}, ratioOnly);
    EXPECT_TRUE(byDescriptor.isArm(byDescriptor.match(f.query)[0]));
    // ...and with neither, the copy is taken for another point and spoils the ratio.
    ArmParams naive = ratioOnly;
    naive.same_point_distance = 0;
    ArmDatabase ungrouped(db, {}, naive);
    EXPECT_EQ(ungrouped.points(), 3u);
    EXPECT_FALSE(ungrouped.isArm(ungrouped.match(f.query)[0]));
}

TEST(ArmDatabase, AGoodRatioFarAwayIsNoArmMatch) {
    TwoFeatures f(0.5f);  // ratio 0.5, but 400 from the nearest: beyond the 250 cap
    ArmDatabase capped(f.db, {});
    EXPECT_FALSE(capped.isArm(capped.match(f.query)[0]));
    cv::Mat near = descriptorAt(f.db.row(0), 200, 5);
    EXPECT_TRUE(capped.isArm(capped.match(near)[0]));
}

TEST(ArmDatabase, LargeDatabasesUseTheKdTreeAndStillFindExactDuplicates) {
    cv::Mat db;
    for (unsigned i = 0; i < 3000; ++i) db.push_back(randomDescriptor(i));
    ArmDatabase arm(db, {});
    cv::Mat q = descriptorAt(db.row(1234), 5, 77);
    auto m = arm.match(q);
    EXPECT_EQ(m[0].nearest, 1234);
    EXPECT_TRUE(arm.isArm(m[0]));
}

TEST(ArmDatabase, EmptyOrForeignDatabasesAreRefused) {
    EXPECT_THROW(ArmDatabase(cv::Mat(), {}), Error);
    EXPECT_THROW(ArmDatabase(cv::Mat(5, 64, CV_32F, cv::Scalar(1)), {}), Error);
    EXPECT_THROW(ArmDatabase(cv::Mat(5, 128, CV_8U, cv::Scalar(1)), {}), Error);
    EXPECT_THROW(ArmDatabase(cv::Mat(5, 128, CV_32F, cv::Scalar(1)), {1, 2}), Error);
    try {
        ArmDatabase(cv::Mat(5, 64, CV_32F, cv::Scalar(1)), {});
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("64"), std::string::npos);
    }
}

TEST(ArmDatabase, TheArmShapeTestFindsTheArmWhereTrainingSawIt) {
    // Training saw four arm features at snapshot 2; this run's arm is 5 cm to the right.
    ArmFeatures trained;
    for (unsigned i = 0; i < 4; ++i) {
        trained.descriptors.push_back(randomDescriptor(10 + i));
        trained.groups.push_back(i);
        trained.positions_m.emplace_back(0.1f * float(i), 0.f, 1.f);
        trained.snapshotOf.push_back(2);
    }
    ArmDatabase arm(trained, {});
    cv::Mat queries;
    std::vector<Eigen::Vector3f> positions;
    for (int i = 0; i < 3; ++i) {  // three arm features seen again
        queries.push_back(cv::Mat(descriptorAt(trained.descriptors.row(i), 50, 20 + i)));
        positions.push_back(trained.positions_m[size_t(i)] + Eigen::Vector3f(0.05f, 0, 0));
    }
    auto matches = arm.match(queries);
    auto frame = arm.alignShape(2, matches, positions);
    ASSERT_TRUE(frame);
    EXPECT_NEAR(frame->offset_m.x(), 0.05f, 1e-5);
    // The fourth arm feature, whose look changed: found by where it is, not by its descriptor.
    EXPECT_TRUE(arm.onArmShape(*frame, Eigen::Vector3f(0.35f + 0.01f, 0.f, 1.f)));
    EXPECT_FALSE(arm.onArmShape(*frame, Eigen::Vector3f(0.35f, 0.1f, 1.f)));
    // Another snapshot number, or too few matches: no test.
    EXPECT_FALSE(arm.alignShape(3, matches, positions));
    matches.resize(2), positions.resize(2);
    EXPECT_FALSE(arm.alignShape(2, matches, positions));
}
