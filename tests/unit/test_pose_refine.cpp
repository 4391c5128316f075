// The stereo pose refit (core/recog/pose_refine.h): weighing depth less than the lateral position
// brings a small object's pose closer to the truth than plain least squares.
#include "core/recog/pose_refine.h"

#include <gtest/gtest.h>

#include <random>

using namespace heft;

namespace {

double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

}  // namespace

TEST(PoseRefine, WeighingDepthLessBringsTheRotationCloser) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> side(-0.035, 0.035);
    std::normal_distribution<double> depthNoise(0, 0.003), lateralNoise(0, 0.0005);
    double plainSum = 0, refinedSum = 0;
    const int trials = 40;
    for (int trial = 0; trial < trials; ++trial) {
        // Ten points on two faces of a 7 cm cube 0.7 m away, turned.
        Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
        truth.linear() = Eigen::AngleAxisd(0.4 + 0.05 * trial, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
        truth.translation() = Eigen::Vector3d(0.05, -0.02, 0.7);
        Eigen::Matrix3Xd P(3, 10), Q(3, 10);
        for (int i = 0; i < 10; ++i) {
            P.col(i) = i % 2 ? Eigen::Vector3d(side(rng), -0.035, side(rng)) : Eigen::Vector3d(0.035, side(rng), side(rng));
            Eigen::Vector3d q = truth * P.col(i);
            Eigen::Vector3d ray = q.normalized(), across = ray.unitOrthogonal(), other = ray.cross(across);
            Q.col(i) = q + ray * depthNoise(rng) + across * lateralNoise(rng) + other * lateralNoise(rng);
        }
        Eigen::Isometry3d plain(Eigen::Matrix4d(Eigen::umeyama(P, Q, false)));
        std::vector<long> all{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
        Eigen::Isometry3d refined = refinePoseAlongRays(P, Q, all, plain, 6.0);
        plainSum += rotationErrorDeg(plain, truth), refinedSum += rotationErrorDeg(refined, truth);
    }
    EXPECT_LT(refinedSum, 0.7 * plainSum) << "plain " << plainSum / trials << " deg, refined " << refinedSum / trials << " deg";
}

TEST(PoseRefine, ExactPointsKeepTheExactPoseAndTooFewKeepTheStart) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    truth.translation() = Eigen::Vector3d(0, 0, 0.8);
    Eigen::Matrix3Xd P(3, 4), Q(3, 4);
    P << 0.03, -0.03, 0.0, 0.01, 0.0, 0.02, -0.03, 0.01, 0.01, 0.0, 0.02, -0.03;
    for (int i = 0; i < 4; ++i) Q.col(i) = truth * P.col(i);
    Eigen::Isometry3d start = truth;
    start.translation() += Eigen::Vector3d(0.004, 0, 0);
    Eigen::Isometry3d refined = refinePoseAlongRays(P, Q, {0, 1, 2, 3}, start, 6.0);
    EXPECT_LT((refined.matrix() - truth.matrix()).norm(), 1e-9);
    Eigen::Isometry3d kept = refinePoseAlongRays(P, Q, {0, 1}, start, 6.0);
    EXPECT_EQ(kept.matrix(), start.matrix());
}
