#include "core/recog/pose_refine.h"

#include <Eigen/Dense>

namespace heft {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

}  // namespace

Eigen::Isometry3d refinePoseAlongRays(const Eigen::Matrix3Xd& P, const Eigen::Matrix3Xd& Q, const std::vector<long>& use,
                                      const Eigen::Isometry3d& start, double ratio, int iterations) {
    if (use.size() < 3 || !(ratio > 0)) return start;
    const double alongWeight = 1.0 / (ratio * ratio);
    std::vector<Eigen::Matrix3d> W;
    for (long i : use) {
        Eigen::Vector3d ray = Q.col(i).normalized();
        W.push_back(Eigen::Matrix3d::Identity() - (1.0 - alongWeight) * ray * ray.transpose());
    }
    Eigen::Isometry3d T = start;
    for (int it = 0; it < iterations; ++it) {
        Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
        for (size_t k = 0; k < use.size(); ++k) {
            Eigen::Vector3d x = T * P.col(use[k]);
            Eigen::Vector3d r = x - Q.col(use[k]);
            Eigen::Matrix<double, 3, 6> J;
            J << -skew(x), Eigen::Matrix3d::Identity();  // x -> (I + [w]x) x + v
            H += J.transpose() * W[k] * J;
            g += J.transpose() * W[k] * r;
        }
        Eigen::Matrix<double, 6, 1> step = H.ldlt().solve(-g);
        if (!step.allFinite()) return start;
        Eigen::Isometry3d update = Eigen::Isometry3d::Identity();
        double angle = step.head<3>().norm();
        if (angle > 1e-12) update.linear() = Eigen::AngleAxisd(angle, step.head<3>() / angle).toRotationMatrix();
        update.translation() = step.tail<3>();
        T = update * T;
        if (step.norm() < 1e-9) break;
    }
    return T;
}

}  // namespace heft
