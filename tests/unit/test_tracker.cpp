#include "core/error.h"
#include "core/teach/trajectory_tracker.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>

using namespace heft;
using heft::test::descriptorAt;
using heft::test::featureSet;
using heft::test::randomDescriptor;

namespace {

TrackerParams paperParams() {
    TrackerParams p;
    p.position_tolerance_m = 0;  // eq. 1 alone, so the radius is exactly ArmSpeed x dt
    p.orientation_threshold_deg = 5, p.descriptor_threshold = 250;  // the paper's gates
    return p;
}

// ArmSpeed 0.1 m/s, frames 0.1 s apart: the radius is 1 cm per frame unseen.
constexpr double kSpeed = 0.1;

}  // namespace

TEST(Tracker, AFeatureWithinEveryGateJoinsTheTrajectory) {
    TrajectoryTracker t(paperParams(), kSpeed);
    cv::Mat d = randomDescriptor(1);
    t.update(featureSet({{{0, 0, 1}, 10, d}}), 0, 0.0);
    auto u = t.update(featureSet({{{0.009, 0, 1}, 14, descriptorAt(d, 240, 2)}}), 1, 0.1);
    EXPECT_EQ(u.joined, 1u);
    EXPECT_EQ(t.size(), 1u);
    EXPECT_EQ(t.find(t.lastAssignment()[0])->length, 2);
}

TEST(Tracker, EachGateAloneRejects) {
    cv::Mat d = randomDescriptor(1);
    struct Case {
        const char* what;
        Eigen::Vector3d p;
        float angle;
        float descriptorDistance;
    } cases[] = {{"beyond ArmSpeed x dt", {0.011, 0, 1}, 10, 100},
                 {"orientation 5.5 deg", {0.005, 0, 1}, 15.5f, 100},
                 {"descriptor 260", {0.005, 0, 1}, 10, 260}};
    for (const auto& c : cases) {
        TrajectoryTracker t(paperParams(), kSpeed);
        t.update(featureSet({{{0, 0, 1}, 10, d}}), 0, 0.0);
        auto u = t.update(featureSet({{c.p, c.angle, descriptorAt(d, c.descriptorDistance, 3)}}), 1, 0.1);
        EXPECT_EQ(u.joined, 0u) << c.what;
        EXPECT_EQ(u.started, 1u) << c.what;
        EXPECT_EQ(t.size(), 2u) << c.what;
    }
}

TEST(Tracker, TheRadiusGrowsWithTheTimeUnseen) {
    TrajectoryTracker t(paperParams(), kSpeed);
    cv::Mat d = randomDescriptor(1);
    t.update(featureSet({{{0, 0, 1}, 10, d}}), 0, 0.0);
    // Three frames later (0.3 s): 3 cm.
    auto u = t.update(featureSet({{{0.029, 0, 1}, 10, descriptorAt(d, 50, 2)}}), 3, 0.3);
    EXPECT_EQ(u.joined, 1u);
}

TEST(Tracker, TheNearestDescriptorWins) {
    TrajectoryTracker t(paperParams(), kSpeed);
    cv::Mat a = randomDescriptor(1), b = descriptorAt(a, 200, 7);
    t.update(featureSet({{{0, 0, 1}, 10, a}, {{0.004, 0, 1}, 10, b}}), 0, 0.0);
    int64_t idB = t.lastAssignment()[1];
    // Nearer to a in space, nearer to b in descriptor.
    auto u = t.update(featureSet({{{0.001, 0, 1}, 10, descriptorAt(b, 30, 9)}}), 1, 0.1);
    EXPECT_EQ(u.joined, 1u);
    EXPECT_EQ(t.lastAssignment()[0], idB);
}

TEST(Tracker, ATrajectoryTakesOneFeaturePerFrame) {
    TrajectoryTracker t(paperParams(), kSpeed);
    cv::Mat d = randomDescriptor(1);
    t.update(featureSet({{{0, 0, 1}, 10, d}}), 0, 0.0);
    auto u = t.update(featureSet({{{0.001, 0, 1}, 10, descriptorAt(d, 10, 2)}, {{0.002, 0, 1}, 10, descriptorAt(d, 5, 3)}}),
                      1, 0.1);
    EXPECT_EQ(u.joined, 1u);
    EXPECT_EQ(u.started, 1u);
}

TEST(Tracker, UnseenTrajectoriesRetireAndMemoryStaysBounded) {
    TrackerParams p = paperParams();
    p.max_unseen_s = 0.5;
    TrajectoryTracker t(p, kSpeed);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    size_t most = 0;
    // 3000 frames of 50 fresh features each, never seen again: 1.5 s x 10 Hz x 50 at most live.
    for (int f = 0; f < 3000; ++f) {
        std::vector<heft::test::FeatureSpec> specs;
        for (int i = 0; i < 50; ++i) specs.push_back({{u(rng), u(rng), 1 + u(rng)}, 0, randomDescriptor(unsigned(f * 50 + i))});
        t.update(featureSet(specs), f, f * 0.1);
        most = std::max(most, t.size());
    }
    EXPECT_LE(most, size_t(50 * 6 + 50));
    EXPECT_GE(most, size_t(50 * 5));
}

TEST(Tracker, TheGridFindsWhatAFullSearchFinds) {
    // Random trajectories, then features near some of them: the assignment must equal a brute
    // force evaluation of Algorithm 2 over every trajectory.
    TrackerParams p = paperParams();
    p.max_unseen_s = 0.4;
    TrajectoryTracker t(p, kSpeed);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    std::vector<heft::test::FeatureSpec> first;
    for (int i = 0; i < 400; ++i) first.push_back({{u(rng), u(rng), 1 + u(rng)}, float(i % 360), randomDescriptor(unsigned(i))});
    t.update(featureSet(first), 0, 0.0);
    std::vector<heft::test::FeatureSpec> next;
    std::normal_distribution<double> n(0, 0.01);
    for (int i = 0; i < 400; i += 2)
        next.push_back({first[size_t(i)].position_m + Eigen::Vector3d(n(rng), n(rng), n(rng)), float(i % 360) + 2,
                        descriptorAt(first[size_t(i)].descriptor, 150, unsigned(1000 + i))});
    t.update(featureSet(next), 2, 0.2);  // radius 2 cm
    for (size_t k = 0; k < next.size(); ++k) {
        int best = -1;
        double bestD = 1e9;
        for (int i = 0; i < 400; ++i) {
            if ((first[size_t(i)].position_m - next[k].position_m).norm() > 0.02) continue;
            if (orientationDifference(first[size_t(i)].angle_deg, next[k].angle_deg) > 5) continue;
            double d = cv::norm(first[size_t(i)].descriptor, next[k].descriptor);
            if (d <= 250 && d < bestD) bestD = d, best = i;
        }
        // Trajectory ids are 1 + the index of the first frame's feature.
        if (best >= 0) {
            EXPECT_EQ(t.lastAssignment()[k], best + 1) << k;
        } else {
            EXPECT_GT(t.lastAssignment()[k], 400) << k;
        }
    }
}

TEST(Tracker, BadInputIsRefused) {
    EXPECT_THROW(TrajectoryTracker(paperParams(), 0.0), Error);
    TrackerParams p;
    p.path_window = 1;
    EXPECT_THROW(TrajectoryTracker(p, kSpeed), Error);
    TrajectoryTracker t(paperParams(), kSpeed);
    StereoFeatureSet s = featureSet({{{0, 0, 1}, 0, randomDescriptor(1)}});
    s.descriptors = cv::Mat(1, 64, CV_32F, cv::Scalar(1));
    EXPECT_THROW(t.update(s, 0, 0), Error);
}
