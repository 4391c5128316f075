#pragma once
// The pose of a stereo detection, refined for stereo's noise. A triangulated point is several
// times less certain along its viewing ray (depth) than across it, so the least-squares rigid fit
// over the inliers, which weighs every direction alike, lets depth noise tilt a small object's
// pose by degrees. This refit weighs each residual's component along the scene point's ray by
// 1 / ratio^2 (Gauss-Newton on the six degrees of freedom, from the RANSAC pose).
#include <Eigen/Geometry>

#include <vector>

namespace heft {

// P: the model's points, Q: the scene's (left camera frame, the camera at the origin), both 3 x N
// over the columns `use`; ratio: depth noise / lateral noise (1: the plain least squares).
Eigen::Isometry3d refinePoseAlongRays(const Eigen::Matrix3Xd& P, const Eigen::Matrix3Xd& Q, const std::vector<long>& use,
                                      const Eigen::Isometry3d& start, double ratio, int iterations = 8);

}  // namespace heft
