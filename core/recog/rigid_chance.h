#pragma once
// The stereo (rigid 3D) path's acceptance test, a contrario like the image path's (verification.h):
// how many detections as good as this one would chance alone give in this scene?
//
// Hypothesis H0: the n matches of a view are unrelated to the object, each scene point a random
// one of the scene's features. A rigid transform is fitted from three matches, which agree by
// chance only if their scene triangle is congruent to the model's (each side within 2r, r the
// inlier tolerance): probability q3, the product of the three sides' chances, each the fraction of
// the scene's point pairs that far apart. Each further match lands within r of where the
// transform puts it with probability p, the fraction of the scene's features within r of that
// place (the scene's own density: clutter that crowds a region makes chance likelier there),
// averaged over the places the fit puts its inliers. Then, as ORSA counts for a homography,
//     NFA = tests * max(1, n - 3) * C(n, k) * C(k, 3) * q3 * p^(k - 3),
// and a detection is accepted when log10 NFA is at most recog.max_log_nfa.
#include "core/recog/rigid_ransac.h"

#include <Eigen/Core>

#include <vector>

namespace heft {

class RigidChance {
public:
    // The scene's features with a finite 3D position (metres); radius: the inlier tolerance (m).
    RigidChance(const std::vector<Eigen::Vector3f>& scenePositions_m, double radius_m);
    // Fraction of the scene's features within the radius of a place (at least one feature's worth).
    double landing(const Eigen::Vector3f& place_m) const;
    // Chance that two of the scene's features lie d +- 2 radius apart (at least one pair's worth).
    double pairAt(double distance_m) const;
    size_t points() const { return points_.size(); }

private:
    std::vector<Eigen::Vector3f> points_;
    std::vector<float> pairDistances_m_;  // sorted; every pair, or a fixed sample of a crowded scene's
    double radius_m_;
};

// log10 NFA of a rigid fit: k inliers of n matches; log10 of q3 and the mean landing chance p as
// above; tests: the hypotheses tried (candidate objects). +infinity below three inliers.
double logNfaRigid(int n, int k, double log10Q3, double p, int tests);

// The number of false alarms of a RANSAC fit of model points P to scene points Q (metres, one
// column per match): p the mean landing chance at the places the fit puts its inliers (the fit
// sought the crowded places, so the scene's mean would flatter chance), q3 of its inliers.
double logNfaOfFit(const Eigen::Matrix3Xd& P, const Eigen::Matrix3Xd& Q, const RigidFit& fit, const RigidChance& chance,
                   int tests);

// log10 q3 of a fit's inliers (scene points, metres): the sides of a typical inlier triangle,
// each side's chance the mean pairAt over the inlier pairs (sampled beyond 60 inliers).
double log10TriangleChance(const RigidChance& chance, const std::vector<Eigen::Vector3f>& inliers_m);

}  // namespace heft
