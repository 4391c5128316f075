// One frame per object for the rigid check: snapshots that share trajectories are brought into
// the reference snapshot's frame; one that shares none joins by its descriptors, or else keeps
// its own view.
#include "core/recog/object_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

using namespace heft;

namespace {

// Object points 0..29 seen by snapshot `id` after the object moved by `pose`; `first`..`last`
// are the points it saw.
void addSnapshot(db::ObjectFeatureSet& set, const std::vector<Eigen::Vector3d>& points, int64_t id,
                 const Eigen::Isometry3d& pose, int first, int last, int64_t pointBase = 0) {
    for (int k = first; k <= last; ++k) {
        set.objectOf.push_back(0);
        set.snapshotOf.push_back(id);
        set.pointOf.push_back(pointBase + k);
        set.positions_m.push_back((pose * points[size_t(k)]).cast<float>());
    }
}

// 30 points of a 8 cm object 0.6 m away.
std::vector<Eigen::Vector3d> objectPoints(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.04, 0.04);
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k < 30; ++k) points.emplace_back(u(rng), u(rng), 0.6 + u(rng));
    return points;
}

// The object turned by deg about a tilted axis and moved dx to the right.
Eigen::Isometry3d moved(double deg, double dx) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.rotate(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d(0.2, 1, 0.1).normalized()));
    T.pretranslate(Eigen::Vector3d(dx, 0.01, 0));
    return T;
}

}  // namespace

TEST(ObjectFrame, SnapshotsSharingTrajectoriesJoinOneFrame) {
    std::vector<Eigen::Vector3d> points = objectPoints(3);
    db::ObjectFeatureSet set;
    set.objectNames = {"cube"};
    addSnapshot(set, points, 10, Eigen::Isometry3d::Identity(), 0, 19);  // the reference: most features
    addSnapshot(set, points, 11, moved(15, 0.02), 10, 25);               // shares 10..19 with it
    addSnapshot(set, points, 12, moved(30, 0.05), 20, 29);               // shares 20..25 with 11 only
    addSnapshot(set, points, 13, moved(45, 0.08), 0, 9, 1000);           // other trajectories, no descriptors: nothing shared
    // A wrong sighting in 11: its point 10 is somewhere else (RANSAC leaves it out).
    set.positions_m.mut(20) += Eigen::Vector3f(0.03f, 0, 0);

    EXPECT_EQ(alignSnapshotsPerObject(set, ObjectFrameParams(RecognitionParams{})), 2);
    for (size_t i = 0; i < set.snapshotOf.size(); ++i) {
        int64_t point = set.pointOf[i];
        if (point >= 1000) {
            EXPECT_EQ(set.snapshotOf[i], 13);
            continue;
        }
        EXPECT_EQ(set.snapshotOf[i], 10);
        if (i == 20) continue;
        EXPECT_LT((set.positions_m[i].cast<double>() - points[size_t(point)]).norm(), 1e-4) << "row " << i;
    }
}

TEST(ObjectFrame, ASnapshotWithoutSharedTrajectoriesJoinsByDescriptors) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.04, 0.04);
    std::uniform_real_distribution<float> d(0, 40);
    std::vector<Eigen::Vector3d> points;
    cv::Mat pointDescriptor(30, 128, CV_32F);
    for (int k = 0; k < 30; ++k) {
        points.emplace_back(u(rng), u(rng), 0.6 + u(rng));
        for (int c = 0; c < 128; ++c) pointDescriptor.at<float>(k, c) = d(rng);
    }
    db::ObjectFeatureSet set;
    set.objectNames = {"cube"};
    Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
    moved.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY())).pretranslate(Eigen::Vector3d(0.03, 0, 0.02));
    addSnapshot(set, points, 10, Eigen::Isometry3d::Identity(), 0, 19);
    addSnapshot(set, points, 11, moved, 5, 22, 1000);  // other trajectories, the same physical points
    for (size_t i = 0; i < set.pointOf.size(); ++i) set.descriptors.push_back(pointDescriptor.row(int(set.pointOf[i] % 1000)));

    EXPECT_EQ(alignSnapshotsPerObject(set, ObjectFrameParams(RecognitionParams{})), 1);
    for (size_t i = 0; i < set.pointOf.size(); ++i) {
        EXPECT_EQ(set.snapshotOf[i], 10);
        EXPECT_LT((set.positions_m[i].cast<double>() - points[size_t(set.pointOf[i] % 1000)]).norm(), 1e-4) << "row " << i;
    }
}

TEST(ObjectFrame, ImageFeaturesAndSingleSnapshotsAreLeftAlone) {
    db::ObjectFeatureSet set;
    set.objectNames = {"box"};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int k = 0; k < 5; ++k) {
        set.objectOf.push_back(0), set.snapshotOf.push_back(k < 3 ? 1 : 2), set.pointOf.push_back(k);
        set.positions_m.emplace_back(nan, nan, nan);
    }
    EXPECT_EQ(alignSnapshotsPerObject(set, ObjectFrameParams(RecognitionParams{})), 0);
    EXPECT_EQ(set.snapshotOf[4], 2);
}

// A snapshot that could not be aligned is tried again once the model has grown: here its first
// correspondences are half wrong (too few agree), and the next snapshot brings the points it
// shares in the right places.
TEST(ObjectFrame, ASnapshotThatFailedIsRetriedWhenTheModelGrows) {
    std::vector<Eigen::Vector3d> points = objectPoints(9);
    db::ObjectFeatureSet set;
    set.objectNames = {"can"};
    addSnapshot(set, points, 10, Eigen::Isometry3d::Identity(), 0, 19);  // the reference
    addSnapshot(set, points, 11, moved(15, 0.02), 15, 29);               // shares 15..19 with it: 5, right
    addSnapshot(set, points, 12, moved(30, 0.04), 8, 13);                // shares 8..13 with it: 6, ...
    addSnapshot(set, points, 12, moved(30, 0.04), 20, 29);               // ... and 20..29 with 11 only
    const size_t first12 = 20 + 15;
    for (size_t k = 0; k < 3; ++k) set.positions_m.mut(first12 + k) += Eigen::Vector3f(0.03f * float(k + 1), 0.02f, 0);  // 8..10 wrong

    EXPECT_EQ(alignSnapshotsPerObject(set, ObjectFrameParams(RecognitionParams{})), 2);
    for (size_t i = 0; i < set.snapshotOf.size(); ++i) {
        EXPECT_EQ(set.snapshotOf[i], 10) << "row " << i;
        if (i >= first12 && i < first12 + 3) continue;
        EXPECT_LT((set.positions_m[i].cast<double>() - points[size_t(set.pointOf[i])]).norm(), 1e-4) << "row " << i;
    }
}
