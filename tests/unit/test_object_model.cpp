// The all-aspect object model (core/recog/object_model.h): snapshots placed in the held object's
// frame by the gripper pose, refined by a rigid fit, points merged by position and descriptor.
#include "core/recog/object_model.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <tuple>

using namespace heft;

namespace {

Eigen::Isometry3d pose(const Eigen::Vector3d& t, double angle_deg, const Eigen::Vector3d& axis) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(angle_deg * M_PI / 180, axis.normalized()).toRotationMatrix();
    T.translation() = t;
    return T;
}

cv::Mat randomDescriptor(std::mt19937& rng) {
    cv::Mat d(1, 128, CV_32F);
    std::uniform_real_distribution<float> u(0, 60);
    for (int i = 0; i < 128; ++i) d.at<float>(i) = u(rng);
    return d;
}

// Adds the object points `model` (gripper frame) seen from a gripper at `cameraFromGripper`.
void addSnapshot(db::ObjectFeatureSet& set, int64_t snapshot, const Eigen::Isometry3d& cameraFromGripper,
                 const std::vector<Eigen::Vector3d>& model, const std::vector<cv::Mat>& descriptors,
                 const std::vector<int64_t>& trajectories) {
    set.cameraFromGripperOf[snapshot] = cameraFromGripper;
    for (size_t i = 0; i < model.size(); ++i) {
        set.objectOf.push_back(0);
        set.snapshotOf.push_back(snapshot);
        set.pointOf.push_back(trajectories[i]);
        set.keypoints.emplace_back(0.f, 0.f);
        set.sizes_px.push_back(4.f);
        set.positions_m.push_back((cameraFromGripper * model[i]).cast<float>());
        set.imageSizeOf.emplace_back(640, 480);
        set.descriptors.push_back(descriptors[i]);
    }
}

struct Cube {
    std::vector<Eigen::Vector3d> points;
    std::vector<cv::Mat> descriptors;
    explicit Cube(int n, unsigned seed = 3) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(-0.035, 0.035);
        for (int i = 0; i < n; ++i) {
            points.emplace_back(u(rng), u(rng), u(rng));
            descriptors.push_back(randomDescriptor(rng));
        }
    }
};

// One object seen from two gripper poses, its points tracked across both (trajectory ids 10...).
struct TwoViews {
    db::ObjectFeatureSet set;
    std::vector<int64_t> ids;
    Eigen::Isometry3d first = pose({0.0, 0.0, 0.7}, 10, Eigen::Vector3d(1, 1, 0));
    Eigen::Isometry3d second = pose({0.05, 0.02, 0.72}, 25, Eigen::Vector3d(0, 1, 0.2));
    explicit TwoViews(int points) {
        set.objectNames = {"cube"};
        for (int i = 0; i < points; ++i) ids.push_back(10 + i);
    }
};

}  // namespace

TEST(ObjectModel, TheGripperPoseRecoversAKnownRotationBetweenSnapshots) {
    // The same twelve points seen twice, the wrist turned by 90 degrees in between: no trajectory
    // spans the turn (new ids), only the pose relates the two snapshots.
    Cube cube(12);
    db::ObjectFeatureSet set;
    set.objectNames = {"cube"};
    std::vector<int64_t> first, second;
    for (int i = 0; i < 12; ++i) first.push_back(100 + i), second.push_back(200 + i);
    Eigen::Isometry3d a = pose({0.1, 0.0, 0.7}, 0, Eigen::Vector3d::UnitY());
    Eigen::Isometry3d b = pose({-0.1, 0.05, 0.75}, 90, Eigen::Vector3d::UnitY());
    addSnapshot(set, 1, a, cube.points, cube.descriptors, first);
    addSnapshot(set, 2, b, cube.points, cube.descriptors, second);
    ObjectModelReport r = placeInObjectFrame(set, ObjectModelParams(RecognitionParams{}));
    EXPECT_EQ(r.placed, 2);
    for (size_t i = 0; i < 24; ++i) {
        EXPECT_LT((set.positions_m[i].cast<double>() - cube.points[i % 12]).norm(), 1e-6) << i;
        EXPECT_EQ(set.snapshotOf[i], 1);  // one view
    }
    // Seen again by descriptor at the same place: one physical point each.
    EXPECT_EQ(r.merged, 12);
    for (size_t i = 0; i < 12; ++i) EXPECT_EQ(set.pointOf[i], set.pointOf[12 + i]);
}

TEST(ObjectModel, ARigidFitCorrectsASlippedGrasp) {
    // The second snapshot's reported pose is 8 mm and 3 degrees off (the object slipped): the
    // points it shares with the first (by trajectory) pull it back.
    Cube cube(15);
    TwoViews two(15);
    auto& [set, ids, a, truth] = two;
    Eigen::Isometry3d slip = pose({0.008, 0, 0}, 3, Eigen::Vector3d::UnitZ());
    addSnapshot(set, 1, a, cube.points, cube.descriptors, ids);
    addSnapshot(set, 2, truth, cube.points, cube.descriptors, ids);
    set.cameraFromGripperOf[2] = truth * slip;  // what the arm reported
    ObjectModelReport r = placeInObjectFrame(set, ObjectModelParams(RecognitionParams{}));
    EXPECT_EQ(r.refined, 1);
    for (size_t i = 15; i < 30; ++i) EXPECT_LT((set.positions_m[i].cast<double>() - cube.points[i - 15]).norm(), 1e-4) << i;
}

TEST(ObjectModel, PointsThatLookAlikeButLieApartStayTwoPoints) {
    // Two faces printed with the same pattern: the second snapshot's features match the first's by
    // descriptor, but lie 7 cm away in the object's frame.
    Cube cube(10);
    std::vector<Eigen::Vector3d> otherFace;
    for (const auto& p : cube.points) otherFace.push_back(p + Eigen::Vector3d(0, 0, 0.07));
    db::ObjectFeatureSet set;
    set.objectNames = {"cube"};
    std::vector<int64_t> first, second;
    for (int i = 0; i < 10; ++i) first.push_back(100 + i), second.push_back(200 + i);
    addSnapshot(set, 1, pose({0, 0, 0.7}, 0, Eigen::Vector3d::UnitX()), cube.points, cube.descriptors, first);
    addSnapshot(set, 2, pose({0, 0, 0.7}, 60, Eigen::Vector3d::UnitX()), otherFace, cube.descriptors, second);
    ObjectModelReport r = placeInObjectFrame(set, ObjectModelParams(RecognitionParams{}));
    EXPECT_EQ(r.merged, 0);
    EXPECT_EQ(r.refined, 0);  // the look-alikes disagree with the pose by far more than a slip
    for (size_t i = 0; i < 10; ++i) {
        EXPECT_NE(set.pointOf[i], set.pointOf[10 + i]);
        EXPECT_LT((set.positions_m[10 + i].cast<double>() - otherFace[i]).norm(), 1e-6);
    }
}

TEST(ObjectModel, SnapshotsWithoutAPoseAreLeftAlone) {
    Cube cube(6);
    db::ObjectFeatureSet set;
    set.objectNames = {"cube"};
    addSnapshot(set, 1, pose({0, 0, 0.7}, 30, Eigen::Vector3d::UnitY()), cube.points, cube.descriptors, {1, 2, 3, 4, 5, 6});
    set.cameraFromGripperOf.clear();
    const auto before = set.positions_m;
    EXPECT_EQ(placeInObjectFrame(set, ObjectModelParams(RecognitionParams{})).placed, 0);
    for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(set.positions_m[i], before[i]);
}

TEST(ObjectModel, AnExactPoseIsNotBentByNoisyPoints) {
    // The arm's pose is right; the points are measured with stereo noise (up to 6 mm, as depth
    // noise at 0.7 m is) and three of the shared ones are wrong matches. A fit within the 1 cm
    // tolerance could still turn the snapshot by degrees: it must not replace the pose.
    Cube cube(20);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> n(-0.006, 0.006);
    TwoViews two(20);
    auto& [set, ids, a, b] = two;
    std::vector<Eigen::Vector3d> noisyA, noisyB;
    for (size_t i = 0; i < cube.points.size(); ++i) {
        noisyA.push_back(cube.points[i] + Eigen::Vector3d(n(rng), n(rng), n(rng)));
        noisyB.push_back(cube.points[i] + Eigen::Vector3d(n(rng), n(rng), n(rng)));
    }
    for (int i = 0; i < 3; ++i) noisyB[size_t(i)] += Eigen::Vector3d(0.03, -0.02, 0.01);
    addSnapshot(set, 1, a, noisyA, cube.descriptors, ids);
    addSnapshot(set, 2, b, noisyB, cube.descriptors, ids);
    ObjectModelReport r = placeInObjectFrame(set, ObjectModelParams(RecognitionParams{}));
    EXPECT_EQ(r.refined, 0);
    for (size_t i = 20; i < 40; ++i) EXPECT_LT((set.positions_m[i].cast<double>() - noisyB[i - 20]).norm(), 1e-5) << i;
}

namespace {

// A cube taught in two grasps: the first grasp sees points [0, 20), the second (the object turned
// by `regrasp` in the gripper) points [firstOfSecond, firstOfSecond + 20) under trajectory ids of
// its own session; two snapshots a grasp, the wrist elsewhere in each. Each snapshot's rows: the
// 20 object points, then `fingerPoints` points of the fingers (fixed in the gripper's frame, the
// same in both grasps) that the arm separation let through as the object's.
struct TwoGrasps {
    Cube cube{40, 5};
    Cube fingers{14, 9};
    db::ObjectFeatureSet set;
    Eigen::Isometry3d regrasp;  // the object's frame in the second grasp's gripper frame
    explicit TwoGrasps(const Eigen::Isometry3d& turn, int firstOfSecond = 10, int fingerPoints = 0) : regrasp(turn) {
        set.objectNames = {"cube"};
        auto part = [&](int from, int to, const Eigen::Isometry3d& inGripper, int64_t ids) {
            std::vector<Eigen::Vector3d> p;
            std::vector<cv::Mat> d;
            std::vector<int64_t> t;
            for (int i = from; i < to; ++i)
                p.push_back(inGripper * cube.points[size_t(i)]), d.push_back(cube.descriptors[size_t(i)]), t.push_back(ids + i);
            for (int i = 0; i < fingerPoints; ++i)  // beside the cube's +-x faces, where the fingers are
                p.push_back(fingers.points[size_t(i)] + Eigen::Vector3d(i % 2 ? 0.05 : -0.05, 0, 0)),
                    d.push_back(fingers.descriptors[size_t(i)]), t.push_back(ids + 500 + i);
            return std::tuple{p, d, t};
        };
        auto [p1, d1, t1] = part(0, 20, Eigen::Isometry3d::Identity(), 1000);
        addSnapshot(set, 1, pose({0.0, 0.0, 0.7}, 0, Eigen::Vector3d::UnitY()), p1, d1, t1);
        addSnapshot(set, 2, pose({0.1, 0.0, 0.7}, 40, Eigen::Vector3d::UnitZ()), p1, d1, t1);
        auto [p2, d2, t2] = part(firstOfSecond, firstOfSecond + 20, regrasp, 2000);
        addSnapshot(set, 3, pose({-0.1, 0.05, 0.7}, 30, Eigen::Vector3d::UnitX()), p2, d2, t2);
        addSnapshot(set, 4, pose({0.0, 0.05, 0.75}, 70, Eigen::Vector3d::UnitY()), p2, d2, t2);
        set.graspOf = {{1, 7}, {2, 7}, {3, 8}, {4, 8}};  // two teaching sessions
    }
};

}  // namespace

TEST(ObjectModel, ASecondGraspIsRegisteredToTheFirstWhateverTheTurnBetweenThem) {
    // Regripped upside down and a quarter turn round: the gripper frames differ by 180 and 90
    // degrees and a shift, far beyond any correction a snapshot may get.
    Eigen::Isometry3d turn = pose({0.01, -0.02, 0.0}, 90, Eigen::Vector3d::UnitZ()) * pose({0, 0, 0}, 180, Eigen::Vector3d::UnitX());
    TwoGrasps g(turn);
    ObjectModelReport report = placeInObjectFrame(g.set, ObjectModelParams(RecognitionParams{}));
    EXPECT_EQ(report.grasps_registered, 1);
    EXPECT_EQ(report.grasps_apart, 0);
    std::map<int64_t, std::set<int64_t>> pointsOfTruth;  // the cube's point -> the model's point ids
    for (size_t r = 0; r < g.set.positions_m.size(); ++r) {
        EXPECT_EQ(g.set.snapshotOf[r], 1) << "row " << r << ": one view of the object";
        // Rows 0-39 are the first grasp's (points 0-19 twice), 40-79 the second's (points 10-29).
        const int i = r < 40 ? int(r % 20) : 10 + int((r - 40) % 20);
        EXPECT_LT((g.set.positions_m[r].cast<double>() - g.cube.points[size_t(i)]).norm(), 1e-6) << "row " << r;
        pointsOfTruth[i].insert(g.set.pointOf[r]);
    }
    // The ten points both grasps saw are one point each, not two.
    for (const auto& [i, ids] : pointsOfTruth) EXPECT_EQ(ids.size(), 1u) << "point " << i;
}

TEST(ObjectModel, FeaturesTheGripperCarriesIntoEveryGraspDoNotRegisterTheGrasps) {
    // Fourteen finger features were learned as the object's in both grasps. They sit at the same
    // place in both gripper frames, so no motion at all explains 14 pairs and the real quarter
    // turn only the 10 object points both grasps saw; but a regrasp moves the object in the
    // fingers, and the turn is what registers the second grasp.
    Eigen::Isometry3d turn = pose({0.01, -0.02, 0.0}, 90, Eigen::Vector3d::UnitZ());
    TwoGrasps g(turn, 10, 14);
    ObjectModelReport report = placeInObjectFrame(g.set, ObjectModelParams(RecognitionParams{}));
    EXPECT_EQ(report.grasps_registered, 1);
    const size_t block = 20 + 14;  // rows per snapshot
    ASSERT_EQ(g.set.positions_m.size(), 4 * block);
    for (size_t r = 2 * block; r < 4 * block; ++r) {
        const size_t k = r % block;
        if (k >= 20) continue;  // the fingers' rows: wherever the turn puts them
        EXPECT_LT((g.set.positions_m[r].cast<double>() - g.cube.points[10 + k]).norm(), 1e-6) << "row " << r;
    }
}

TEST(ObjectModel, AGraspThatSharesNothingWithTheModelStaysItsOwnView) {
    // The second grasp saw points [20, 40), none of which the first saw: no fit can register it,
    // and none is forced on it. It stays a view of its own, in its own gripper's frame.
    Eigen::Isometry3d turn = pose({0, 0, 0}, 90, Eigen::Vector3d::UnitZ());
    TwoGrasps g(turn, 20);
    ObjectModelReport report = placeInObjectFrame(g.set, ObjectModelParams(RecognitionParams{}));
    EXPECT_EQ(report.grasps_registered, 0);
    EXPECT_EQ(report.grasps_apart, 1);
    for (size_t r = 40; r < 80; ++r) {
        EXPECT_EQ(g.set.snapshotOf[r], 3) << "row " << r;
        const size_t i = 20 + (r - 40) % 20;
        EXPECT_LT((g.set.positions_m[r].cast<double>() - turn * g.cube.points[i]).norm(), 1e-6) << "row " << r;
    }
    for (size_t r = 0; r < 40; ++r) EXPECT_EQ(g.set.snapshotOf[r], 1);
}
