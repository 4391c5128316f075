#include "core/recog/rigid_chance.h"

#include "core/recog/pair_distances.h"

#include <algorithm>
#include <cmath>

namespace heft {

namespace {
// Every pair of up to this many features; beyond, a fixed sample of as many pairs: the distances'
// distribution, not each pair, is what the chances need (20,000 pairs estimate a 1% chance to 7%),
// and sorting them must stay well under a stereo frame's recognition time.
constexpr size_t kAllPairsUpTo = 200;
constexpr size_t kTrianglePoints = 60;
}  // namespace

RigidChance::RigidChance(const std::vector<Eigen::Vector3f>& scene, double radius_m) : radius_m_(radius_m) {
    for (const auto& p : scene)
        if (p.allFinite()) points_.push_back(p);
    pairDistances_m_ = sortedPairDistances(
        points_.size(), [&](size_t i, size_t j) { return std::optional<float>((points_[i] - points_[j]).norm()); },
        kAllPairsUpTo, 2011u);  // fixed: the same scene gives the same chances
}

double RigidChance::landing(const Eigen::Vector3f& place) const {
    if (points_.empty()) return 1;
    const float r2 = float(radius_m_ * radius_m_);
    size_t near = 0;
    for (const auto& p : points_) near += (p - place).squaredNorm() <= r2;
    return double(std::max<size_t>(near, 1)) / double(points_.size());
}

double RigidChance::pairAt(double d) const {
    if (pairDistances_m_.empty()) return 1;
    auto lo = std::lower_bound(pairDistances_m_.begin(), pairDistances_m_.end(), float(d - 2 * radius_m_));
    auto hi = std::upper_bound(pairDistances_m_.begin(), pairDistances_m_.end(), float(d + 2 * radius_m_));
    return double(std::max<std::ptrdiff_t>(hi - lo, 1)) / double(pairDistances_m_.size());
}

double logNfaRigid(int n, int k, double log10Q3, double p, int tests) {
    if (k < 3 || n < k) return INFINITY;
    return std::log10(std::max(1, tests)) + std::log10(std::max(1, n - 3)) + log10Binomial(n, k) + log10Binomial(k, 3) +
           log10Q3 + (k - 3) * std::log10(std::clamp(p, 1e-12, 1.0));
}

double log10TriangleChance(const RigidChance& chance, const std::vector<Eigen::Vector3f>& inliers) {
    // Evenly spread over the inliers when they are many: any three of them could have been the sample.
    std::vector<Eigen::Vector3f> pts;
    const size_t step = std::max<size_t>(1, (inliers.size() + kTrianglePoints - 1) / kTrianglePoints);
    for (size_t i = 0; i < inliers.size(); i += step) pts.push_back(inliers[i]);
    double sum = 0;
    size_t pairs = 0;
    for (size_t i = 0; i < pts.size(); ++i)
        for (size_t j = i + 1; j < pts.size(); ++j) sum += chance.pairAt((pts[i] - pts[j]).norm()), ++pairs;
    if (pairs == 0) return 0;
    return 3 * std::log10(std::clamp(sum / double(pairs), 1e-12, 1.0));
}

double logNfaOfFit(const Eigen::Matrix3Xd& P, const Eigen::Matrix3Xd& Q, const RigidFit& fit, const RigidChance& chance,
                   int tests) {
    double landing = 0;
    std::vector<Eigen::Vector3f> inliers;
    for (long i : fit.inliers) {
        landing += chance.landing((fit.transform * P.col(i)).cast<float>());
        inliers.push_back(Q.col(i).cast<float>());
    }
    return logNfaRigid(int(P.cols()), int(fit.inliers.size()), log10TriangleChance(chance, inliers),
                       landing / double(std::max<size_t>(1, fit.inliers.size())), tests);
}

}  // namespace heft
