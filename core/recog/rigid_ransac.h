#pragma once
// The rigid transform between two sets of corresponding 3D points, robust to wrong pairs:
// RANSAC over triples (a pair's distance, which a rigid motion keeps, is tested before fitting),
// Umeyama's least squares on the best triple's inliers, the inliers counted again. Used by the
// recognizer's rigid check and by the alignment of an object's snapshots.
#include <Eigen/Geometry>

#include <random>
#include <vector>

namespace heft {

struct RigidFit {
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // p -> q
    std::vector<long> inliers;  // columns within the tolerance after the refit
};

// False when no triple agrees with at least 3 pairs (fewer than 3 points among them).
bool fitRigidRansac(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& q, double tolerance_m, int iterations,
                    std::mt19937& rng, RigidFit& out);

}  // namespace heft
