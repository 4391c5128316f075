#include "core/recog/rigid_ransac.h"

#include <cmath>

namespace heft {

bool fitRigidRansac(const Eigen::Matrix3Xd& P, const Eigen::Matrix3Xd& Q, double tol, int iterations, std::mt19937& rng,
                    RigidFit& out) {
    const long n = P.cols();
    if (n < 3 || Q.cols() != n) return false;
    auto inliersOf = [&](const Eigen::Matrix4d& T, std::vector<long>* in) {
        int count = 0;
        for (long i = 0; i < n; ++i)
            if (((T.topLeftCorner<3, 3>() * P.col(i) + T.topRightCorner<3, 1>()) - Q.col(i)).norm() < tol) {
                ++count;
                if (in) in->push_back(i);
            }
        return count;
    };
    std::uniform_int_distribution<long> pick(0, n - 1);
    Eigen::Matrix4d best = Eigen::Matrix4d::Identity();
    int bestCount = -1;
    for (int it = 0; it < iterations; ++it) {
        long a = pick(rng), b = pick(rng), c = pick(rng);
        if (a == b || b == c || a == c) continue;
        Eigen::Matrix3d p, q;
        p << P.col(a), P.col(b), P.col(c);
        q << Q.col(a), Q.col(b), Q.col(c);
        if (std::abs((p.col(0) - p.col(1)).norm() - (q.col(0) - q.col(1)).norm()) > 2 * tol) continue;
        Eigen::Matrix4d T = Eigen::umeyama(p, q, false);
        int count = inliersOf(T, nullptr);
        if (count > bestCount) bestCount = count, best = T;
    }
    if (bestCount < 3) return false;
    std::vector<long> in;
    inliersOf(best, &in);
    Eigen::Matrix3Xd pi(3, long(in.size())), qi(3, long(in.size()));
    for (size_t i = 0; i < in.size(); ++i) pi.col(long(i)) = P.col(in[i]), qi.col(long(i)) = Q.col(in[i]);
    Eigen::Matrix4d refit = Eigen::umeyama(pi, qi, false);
    out.inliers.clear();
    inliersOf(refit, &out.inliers);
    out.transform = Eigen::Isometry3d(refit);
    return true;
}

}  // namespace heft
