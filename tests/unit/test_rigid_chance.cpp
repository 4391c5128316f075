// The stereo path's a-contrario acceptance (core/recog/rigid_chance.h): what chance explains is
// rejected, what it cannot is kept, and crowded clutter makes chance likelier.
#include "core/recog/rigid_chance.h"
#include "core/recog/rigid_ransac.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace heft;

namespace {

constexpr double kTolerance_m = 0.02;  // recog.ransac_m

// A table-top scene: n features on a 1 m x 0.6 m wall 1.2 m away and a 0.8 m deep table below it.
std::vector<Eigen::Vector3f> clutter(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < n; ++i) {
        if (i % 2) pts.emplace_back(u(rng) - 0.5f, u(rng) * 0.6f - 0.4f, 1.2f);
        else pts.emplace_back(u(rng) - 0.5f, 0.2f, 0.4f + 0.8f * u(rng));
    }
    return pts;
}

// A small object's learned points: a 6 cm cube's faces.
Eigen::Matrix3Xd cubePoints(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.03, 0.03);
    Eigen::Matrix3Xd P(3, n);
    for (int i = 0; i < n; ++i) {
        Eigen::Vector3d p(u(rng), u(rng), u(rng));
        p[i % 3] = i % 2 ? 0.03 : -0.03;
        P.col(i) = p;
    }
    return P;
}

}  // namespace

TEST(RigidChance, LandingAndPairChancesAreTheScenesOwn) {
    std::vector<Eigen::Vector3f> scene = clutter(400, 1);
    for (int i = 0; i < 100; ++i) scene.emplace_back(0.2f + 0.001f * float(i % 10), 0.1f, 0.8f + 0.001f * float(i / 10));
    RigidChance chance(scene, kTolerance_m);
    EXPECT_EQ(chance.points(), 500u);
    // A crowded patch: a quarter of the scene within 2 cm; empty space: one feature's worth.
    EXPECT_GT(chance.landing({0.205f, 0.1f, 0.805f}), 0.19);
    EXPECT_NEAR(chance.landing({3, 3, 3}), 1.0 / 500, 1e-9);
    // Pairs 0.5 m apart are common in a metre-wide scene, pairs 5 m apart do not exist.
    EXPECT_GT(chance.pairAt(0.5), 0.03);
    EXPECT_LT(chance.pairAt(5.0), 1e-4);
    // Features without depth are no part of the scene's geometry.
    std::vector<Eigen::Vector3f> withNan = scene;
    withNan.emplace_back(NAN, 0.f, 1.f);
    EXPECT_EQ(RigidChance(withNan, kTolerance_m).points(), 500u);
}

TEST(RigidChance, NumberOfFalseAlarms) {
    // Many inliers of few matches: no chance; three of many: chance.
    EXPECT_LT(logNfaRigid(12, 10, -3, 0.01, 10), -10);
    EXPECT_GT(logNfaRigid(40, 3, -3, 0.01, 10), 0);
    // More inliers, or a sparser scene, make chance less likely.
    EXPECT_LT(logNfaRigid(20, 8, -3, 0.01, 10), logNfaRigid(20, 6, -3, 0.01, 10));
    EXPECT_LT(logNfaRigid(20, 6, -3, 0.001, 10), logNfaRigid(20, 6, -3, 0.01, 10));
    EXPECT_TRUE(std::isinf(logNfaRigid(10, 2, -3, 0.01, 1)));
}

// The case it must reject: a cube's 30 matches all to clutter, each scene point a random one of
// the scene's (the hypothesis the test is built on). RANSAC finds the best fit chance gives, in
// 200 such scenes; the test says chance made it. Its bound: at most 10^max_log_nfa such
// detections expected per scene and test, so of 200 scenes with ten tests each, one may pass.
TEST(RigidChance, RejectsTheBestFitChanceAloneGives) {
    const std::vector<Eigen::Vector3f> scene = clutter(300, 2);
    const RigidChance chance(scene, kTolerance_m);
    std::mt19937 rng(3);
    std::uniform_int_distribution<size_t> pick(0, scene.size() - 1);
    int fits = 0, accepted = 0;
    for (unsigned trial = 0; trial < 200; ++trial) {
        const Eigen::Matrix3Xd P = cubePoints(30, 10 + trial);
        Eigen::Matrix3Xd Q(3, 30);
        for (int i = 0; i < 30; ++i) Q.col(i) = scene[pick(rng)].cast<double>();
        RigidFit fit;
        if (!fitRigidRansac(P, Q, kTolerance_m, 500, rng, fit)) continue;
        ++fits;
        const double logNfa = logNfaOfFit(P, Q, fit, chance, 10);
        accepted += logNfa <= 0;
        EXPECT_TRUE(logNfa > 0 || fit.inliers.size() == 3) << "trial " << trial << ": " << fit.inliers.size() << " inliers";
    }
    EXPECT_GE(fits, 5);  // chance does fit three or more of thirty
    EXPECT_LE(accepted, 1);
}

// The case it must keep: the cube held 0.7 m away, 4 of its 8 matches right (2 mm of stereo
// noise), the others clutter; even 3 right of 4, as Figure 8's first snapshots give.
TEST(RigidChance, KeepsAFewRightMatchesOfASmallObject) {
    const std::vector<Eigen::Vector3f> scene0 = clutter(600, 4);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 1, 0.2).normalized()));
    pose.translation() = Eigen::Vector3d(0.05, 0.05, 0.7);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0, 0.002);
    std::uniform_int_distribution<size_t> pick(0, scene0.size() - 1);
    for (auto [n, right] : {std::pair{8, 4}, std::pair{4, 3}}) {
        const Eigen::Matrix3Xd P = cubePoints(n, 20);
        Eigen::Matrix3Xd Q(3, n);
        std::vector<Eigen::Vector3f> scene = scene0;
        for (int i = 0; i < n; ++i) {
            Q.col(i) = i < right ? Eigen::Vector3d(pose * P.col(i) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)))
                                 : scene0[pick(rng)].cast<double>();
            if (i < right) scene.push_back(Q.col(i).cast<float>());
        }
        const RigidChance chance(scene, kTolerance_m);
        RigidFit fit;
        ASSERT_TRUE(fitRigidRansac(P, Q, kTolerance_m, 2000, rng, fit));
        EXPECT_EQ(int(fit.inliers.size()), right);
        EXPECT_LT(logNfaOfFit(P, Q, fit, chance, 10), 0) << right << " of " << n;
    }
}
