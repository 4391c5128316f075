// The stereo path of Recognizer: a rigid 3D transform per candidate view, its chance test, looser
// and top-down matches, further instances, and the veto of contradicted matches.
#include "core/recog/recognizer.h"

#include "core/recog/acceptance/acceptance_test.h"

#include "core/error.h"
#include "core/recog/arbitration.h"
#include "core/recog/feature_size.h"
#include "core/recog/object_frame.h"
#include "core/recog/object_model.h"
#include "core/recog/pair_distances.h"
#include "core/recog/pose_refine.h"
#include "core/recog/rigid_chance.h"
#include "core/recog/rigid_ransac.h"
#include "core/recog/view_matches.h"
#include "core/teach/descriptor.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

namespace heft {

namespace {

// The pose of an accepted rigid check, refitted to the inliers within half the check's tolerance
// (when three or more are): RANSAC's inliers reach recog.ransac_m (2 cm), a quarter of a small
// object, and the farthest of them, often a near miss of another point, tilt the pose.
// Then refined for stereo's noise along the rays (pose_refine.h).
Eigen::Isometry3d polishedPose(const Eigen::Matrix3Xd& P, const Eigen::Matrix3Xd& Q, const RigidFit& fit, double tolerance_m,
                               double depthNoise) {
    std::vector<long> close;
    for (long i : fit.inliers)
        if ((fit.transform * P.col(i) - Q.col(i)).norm() <= tolerance_m) close.push_back(i);
    if (close.size() < 3) close = fit.inliers;
    return refinePoseAlongRays(P, Q, close, fit.transform, depthNoise);
}

}  // namespace

void Recognizer::checkRigid(const SceneFeatures& scene, const std::vector<Correspondence>& all, const RigidChance& chance,
                            int tests, Detection& d) const {
    std::mt19937 rng(12345u);
    int bestInliers = -1;
    // The three views with most matches are tried; the one with most inliers wins.
    for (int rank = 0; rank < 3; ++rank) {
        int64_t view = 0;
        auto pairs = viewMatches(all, set_.snapshotOf, rank, &view);
        if (int(pairs.size()) < params_.min_matches) {
            if (rank == 0)
                d.viewMatches = int(pairs.size()), reject(d, kStageMatches, "too few matches in one view (" +
                                                                          std::to_string(pairs.size()) + " < " +
                                                                          std::to_string(params_.min_matches) + ")");
            break;
        }
        Eigen::Matrix3Xd P(3, long(pairs.size())), Q(3, long(pairs.size()));
        for (size_t i = 0; i < pairs.size(); ++i) {
            P.col(long(i)) = set_.positions_m[size_t(pairs[i].row)].cast<double>();
            Q.col(long(i)) = scene.positions_m[size_t(pairs[i].scene)].cast<double>();
        }
        RigidFit fit;
        if (!fitRigidRansac(P, Q, params_.ransac_m, params_.ransac_iterations, rng, fit)) continue;
        const std::vector<long>& in = fit.inliers;
        int n = int(in.size());
        if (n <= bestInliers) continue;
        bestInliers = n;
        d.view = view, d.viewMatches = int(pairs.size()), d.inliers = n;
        d.inlierFeatures.clear();
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        d.inlierViewPoints.clear();
        for (long i : in) {
            d.inlierFeatures.push_back(pairs[size_t(i)].scene), centroid += Q.col(i);
            d.inlierViewPoints.push_back(set_.keypoints[size_t(pairs[size_t(i)].row)]);
        }
        d.pose = polishedPose(P, Q, fit, params_.ransac_m / 2, params_.pose_depth_noise);
        d.position_m = centroid / std::max(1, n);
        d.logNfa = logNfaOfFit(P, Q, fit, chance, tests);
        d.rejectedBecause.clear(), d.rejectedBy.clear();
    }
    if (bestInliers < 0) {
        if (d.rejectedBecause.empty()) reject(d, kStageFit, "no rigid transform fits the matches");
        return;
    }
    runAcceptance(rigidAcceptanceTests(), d, {scene, params_, {}, tests});
}

// A rigid check the ratio test's matches cannot pass alone (two of a small face's, say) may take
// the matches that come near it (recog.fit_ratio, and as close as the same point seen again,
// recog.fit_distance): their nearest is the object, a little less sure. Its inliers must still
// hold recog.min_ratio_inliers of the sure ones, so that chance cannot make a detection from
// looser matches alone (and those surer than the ratio test asks, recog.fit_anchor_ratio); what
// the strict check decided stands wherever it made a detection.
void Recognizer::checkRigidWithLooserMatches(const SceneFeatures& scene, const std::vector<Correspondence>& all,
                                             const std::vector<int>& nearest, const std::vector<float>& ratios,
                                             const RigidChance& chance, int tests, Detection& d) const {
    Detection trial = d;
    trial.rejectedBecause.clear(), trial.rejectedBy.clear();
    checkRigid(scene, all, chance, tests, trial);
    if (!trial.rejectedBecause.empty()) return;
    int sure = 0;
    for (int i : trial.inlierFeatures)
        sure += nearest[size_t(i)] >= 0 && ratios[size_t(i)] < params_.fit_anchor_ratio;
    if (sure < params_.min_ratio_inliers) {
        d.rejectedBecause += "; with the looser matches " + std::to_string(sure) + " of " + std::to_string(trial.inliers) +
                             " inliers pass recog.fit_anchor_ratio (" + std::to_string(params_.min_ratio_inliers) + " needed)";
        return;
    }
    // Lowe (2004, 7.3) weighs every feature that agrees with the pose: the looser pose must be
    // borne out by the object's other points, where it puts them (top-down matching).
    std::vector<int> claimed(nearest.size(), -1);
    for (int i : trial.inlierFeatures) claimed[size_t(i)] = trial.objectIndex;
    matchTopDown(scene, trial, claimed);
    const int support = trial.inliers + trial.topDownMatches;
    trial.topDownMatches = 0;  // counted again when the detections claim their features
    if (support < params_.min_looser_support) {
        d.rejectedBecause += "; with the looser matches " + std::to_string(support) + " features agree with the pose (" +
                             std::to_string(params_.min_looser_support) + " needed)";
        return;
    }
    d = std::move(trial);
}

// Lowe (2004, 7.4): an accepted pose predicts where each of the view's points lies in the scene;
// a scene feature there that looks like the point is the object's, even where the ratio test
// refused it (a similar feature elsewhere in the database) or its nearest neighbour was in
// another view. The pose already rules out the clutter, which is why the ratio is not needed.
void Recognizer::matchTopDown(const SceneFeatures& scene, Detection& d, std::vector<int>& recognized) const {
    auto it = rowsOfView_.find(d.view);
    if (it == rowsOfView_.end() || (!d.pose && d.homography.empty())) return;
    const bool stereo = d.pose.has_value();
    std::vector<int> rows;
    std::vector<Eigen::Vector3f> placed;  // stereo: the view's points in the scene's frame
    std::vector<cv::Point2f> projected;   // image: the view's keypoints in the scene image
    for (int r : it->second) {
        if (set_.objectOf[size_t(r)] != d.objectIndex) continue;
        if (stereo && !set_.positions_m[size_t(r)].allFinite()) continue;
        rows.push_back(r);
    }
    if (rows.empty()) return;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
    if (stereo) {
        Eigen::Isometry3f T = d.pose->cast<float>();
        for (int r : rows) placed.push_back(T * set_.positions_m[size_t(r)]);
        for (const auto& p : placed) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    } else {
        std::vector<cv::Point2f> points;
        for (int r : rows) points.push_back(set_.keypoints[size_t(r)]);
        cv::perspectiveTransform(points, projected, d.homography);
    }
    const float tol = float(stereo ? params_.ransac_m : params_.ransac_px * scene.pixelScale), tol2 = tol * tol;
    const float maxDescriptor2 = float(params_.top_down_distance * params_.top_down_distance);
    lo.array() -= tol, hi.array() += tol;
    // The stored descriptors may be bytes (the feature store's): each compared as float.
    const cv::Mat& stored = set_.descriptors;
    float row[kSiftDescriptorSize];
    auto distance2 = [&](const float* sd, int r) {
        if (stored.type() == CV_32F) return cv::hal::normL2Sqr_(sd, stored.ptr<float>(r), stored.cols);
        const uint8_t* b = stored.ptr<uint8_t>(r);
        for (int c = 0; c < stored.cols; ++c) row[c] = float(b[c]);
        return cv::hal::normL2Sqr_(sd, row, stored.cols);
    };
    for (int i = 0; i < scene.descriptors.rows; ++i) {
        if (recognized[size_t(i)] >= 0) continue;
        float best = INFINITY;
        const float* sd = scene.descriptors.ptr<float>(i);
        if (stereo) {
            const Eigen::Vector3f& q = scene.positions_m[size_t(i)];
            if (!q.allFinite() || (q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
            for (size_t k = 0; k < rows.size(); ++k)
                if ((placed[k] - q).squaredNorm() < tol2)
                    best = std::min(best, distance2(sd, rows[k]));
        } else {
            cv::Point2f q = scene.points[size_t(i)];
            for (size_t k = 0; k < rows.size(); ++k) {
                cv::Point2f e = projected[k] - q;
                if (e.dot(e) < tol2)
                    best = std::min(best, distance2(sd, rows[k]));
            }
        }
        if (best <= maxDescriptor2) recognized[size_t(i)] = d.objectIndex, ++d.topDownMatches;
    }
}

// An accepted stereo pose's object as it stands in the scene: the box its view's points fill, in
// the view's own frame and widened by the tolerance, and the pose that places it. A scene point
// in that box lies on the object as placed, whether or not a learned point is near it (a few
// snapshots learn a face sparsely).
struct Recognizer::PlacedObject {
    Eigen::Isometry3f objectFromScene = Eigen::Isometry3f::Identity();
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    bool covers(const Eigen::Vector3f& q) const {
        if (!q.allFinite()) return false;
        const Eigen::Vector3f p = objectFromScene * q;
        return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    }
};

Recognizer::PlacedObject Recognizer::placedObject(const Detection& d) const {
    PlacedObject p;
    auto it = rowsOfView_.find(d.view);
    if (!d.pose || it == rowsOfView_.end()) return p;
    p.objectFromScene = d.pose->cast<float>().inverse();
    for (int row : it->second)
        if (set_.objectOf[size_t(row)] == d.objectIndex && set_.positions_m[size_t(row)].allFinite())
            p.lo = p.lo.cwiseMin(set_.positions_m[size_t(row)]), p.hi = p.hi.cwiseMax(set_.positions_m[size_t(row)]);
    p.lo.array() -= float(params_.ransac_m), p.hi.array() += float(params_.ransac_m);
    return p;
}

// Every instance (issue 17): the same object standing twice in a stereo frame. The matches the
// first pose neither takes as inliers nor places on the object are tried again, as the image path
// does with the matches outside an instance's outline; each further instance passes the same check.
void Recognizer::findFurtherRigidInstances(const SceneFeatures& scene, std::vector<Correspondence> remaining,
                                           const RigidChance& chance, int tests, std::vector<Detection>& detections) const {
    const Detection first = detections.back();
    std::vector<PlacedObject> placed{placedObject(first)};
    std::set<int> used(first.inlierFeatures.begin(), first.inlierFeatures.end());
    for (int instance = 1; instance < params_.max_instances; ++instance) {
        std::erase_if(remaining, [&](const Correspondence& c) {
            if (used.count(c.scene)) return true;
            for (const auto& p : placed)
                if (p.covers(scene.positions_m[size_t(c.scene)])) return true;
            return false;
        });
        if (int(remaining.size()) < params_.min_matches) return;
        Detection d;
        d.object = first.object, d.objectIndex = first.objectIndex, d.matches = int(remaining.size());
        checkRigid(scene, remaining, chance, tests, d);
        if (!d.rejectedBecause.empty() || d.inliers < params_.min_instance_inliers) return;
        used.insert(d.inlierFeatures.begin(), d.inlierFeatures.end());
        placed.push_back(placedObject(d));
        detections.push_back(std::move(d));
    }
}

// Lowe (2004, 7.4) the other way round: an accepted pose also says where the object is not. A
// ratio-test match to a detected object that lies outside the object as its pose places it (the
// box of its learned points) is the clutter's: in the aspects experiment, most false matches
// beside a detected cube. Only a detection of the matched point's own view speaks (the pose
// places that view's points); a match every such detection contradicts is left unanswered, as the
// ratio test would leave it. Features a detection claimed (inliers, top-down) are not asked again.
void Recognizer::vetoContradictedMatches(const SceneFeatures& scene, const std::vector<int>& nearest, const Recognition& r,
                                         std::vector<uint8_t>& vetoed) const {
    std::vector<PlacedObject> placed;
    for (const Detection& d : r.detections) placed.push_back(placedObject(d));
    for (size_t i = 0; i < nearest.size(); ++i) {
        const int row = nearest[i];
        if (row < 0 || r.recognizedObject[i] >= 0) continue;
        bool spoken = false, agrees = false;
        for (size_t k = 0; k < placed.size() && !agrees; ++k) {
            const Detection& d = r.detections[k];
            if (d.objectIndex != set_.objectOf[size_t(row)] || d.view != set_.snapshotOf[size_t(row)]) continue;
            if (d.pose) {
                const Eigen::Vector3f& q = scene.positions_m[i];
                if (!q.allFinite() || !set_.positions_m[size_t(row)].allFinite()) continue;
                spoken = true;
                agrees = placed[k].covers(q);
            } else if (d.corners.size() >= 3) {
                spoken = true;
                agrees = cv::pointPolygonTest(d.corners, scene.points[i], false) >= 0;
            }
        }
        vetoed[i] = spoken && !agrees;
    }
}

}  // namespace heft
