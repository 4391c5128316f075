#include "core/recog/recognizer.h"

#include "core/error.h"
#include "core/recog/feature_size.h"
#include "core/recog/object_frame.h"
#include "core/recog/object_model.h"
#include "core/recog/pair_distances.h"
#include "core/recog/pose_refine.h"
#include "core/recog/rigid_chance.h"
#include "core/recog/rigid_ransac.h"
#include "core/teach/descriptor.h"
#include "core/parallel_tasks.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

namespace heft {

void RecognitionParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_RECOG_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void RecognitionParams::validate() const {
    const std::string prefix = "recog.";
    HEFT_RECOG_PARAMS(HEFT_PARAM_CHECK)
}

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

// Fewer queries than this per block are not worth a task of their own.
constexpr int kQueriesPerBlock = 64;

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Below this many features an exact linear search is as fast as the KD-trees.
constexpr int kLinearBelow = 4000;
constexpr uint64_t kIndexSeed = 0x5eed2011u;  // any fixed value: the KD-trees of one database are always the same

std::vector<double> reprojectionErrors(const cv::Mat& H, const std::vector<cv::Point2f>& src,
                                       const std::vector<cv::Point2f>& dst) {
    std::vector<cv::Point2f> proj;
    cv::perspectiveTransform(src, proj, H);
    std::vector<double> e(src.size());
    for (size_t i = 0; i < src.size(); ++i) e[i] = cv::norm(proj[i] - dst[i]);
    return e;
}

}  // namespace

Recognizer::Recognizer(db::ObjectFeatureSet features, RecognitionParams params, const IndexFile* indexFile)
    : set_(std::move(features)), params_(params) {
    params_.validate();
    if (set_.descriptors.rows > 0 && set_.descriptors.cols != kSiftDescriptorSize)
        throw Error("the object database's descriptors have " + std::to_string(set_.descriptors.cols) +
                    " values; Heft uses " + std::to_string(kSiftDescriptorSize));
    if (params_.layout) learnLayouts();
    sizes_m_ = physicalSizes(set_);
    if (set_.descriptors.rows < 2) return;
    if (params_.object_frame) {
        // Snapshots with the gripper's pose go into the held object's frame (one all-aspect model);
        // the others are aligned to it, or to each other, by the points they share.
        placeInObjectFrame(set_, ObjectModelParams::from(params_));
        alignSnapshotsPerObject(set_, ObjectFrameParams(params_));
    }
    // Rows [0, objectRows_) are the objects', the rest the negatives (the arm's).
    objectRows_ = set_.descriptors.rows;
    for (int r = 0; r < objectRows_; ++r) rowsOfView_[set_.snapshotOf[size_t(r)]].push_back(r);
    if (params_.arm_negatives && set_.negatives.rows > 0 && set_.negatives.cols == set_.descriptors.cols)
        cv::vconcat(set_.descriptors, set_.negatives, indexed_);
    else
        indexed_ = set_.descriptors;
    if (indexed_.rows < kLinearBelow) {
        index_ = std::make_unique<cv::flann::Index>(indexed_, cv::flann::LinearIndexParams());
        indexSource_ = "linear";
        return;
    }
    if (!indexed_.isContinuous()) indexed_ = indexed_.clone();
    const bool keep = indexFile && params_.keep_index;
    IndexKey key;
    if (keep) {
        key = {indexFile->revision, indexed_.rows, indexed_.cols, checksumOf(indexed_), params_.kd_trees, kIndexSeed};
        index_ = loadIndexFile(*indexFile, key, indexed_);
    }
    if (index_) {
        indexSource_ = "loaded";
    } else {
        // The randomised KD-trees draw from OpenCV's thread-wide RNG, whose state depends on all
        // that ran before in the thread: the same database must give the same trees (and so the
        // same approximate neighbours) in `heft experiment fig8` and in `heft compare` on its
        // stored files. A fixed seed for the build, and the caller's RNG state given back.
        cv::RNG caller = cv::theRNG();
        cv::theRNG() = cv::RNG(kIndexSeed);
        index_ = std::make_unique<cv::flann::Index>(indexed_, cv::flann::KDTreeIndexParams(params_.kd_trees));
        cv::theRNG() = caller;
        indexSource_ = "built";
        if (keep) saveIndexFile(*index_, *indexFile, key);
    }
}

Recognizer::~Recognizer() = default;

void Recognizer::matchAll(const SceneFeatures& scene, std::vector<int>& nearest, std::vector<int>& loose,
                          Recognition& r) const {
    int n = scene.descriptors.rows;
    nearest.assign(size_t(n), -1);
    loose.assign(size_t(n), -1);
    r.nearestRow.assign(size_t(n), -1);
    r.nearestDistance.assign(size_t(n), INFINITY);
    r.nearestRatio.assign(size_t(n), 1.f);
    if (!index_ || n == 0) return;
    int k = std::min(params_.neighbours, indexed_.rows);
    cv::Mat idx(n, k, CV_32S), dist(n, k, CV_32F);
    // Queries are independent and the index is only read: blocks of them on the cores, each
    // writing its own rows (the same neighbours as one call, in a fraction of the time).
    const int blocks = std::clamp(n / kQueriesPerBlock, 1, std::max(1, cv::getNumThreads()));
    runTasks(blocks, [&](int b) {
        const int r0 = n * b / blocks, r1 = n * (b + 1) / blocks;
        cv::Mat idxPart = idx.rowRange(r0, r1), distPart = dist.rowRange(r0, r1);
        index_->knnSearch(scene.descriptors.rowRange(r0, r1), idxPart, distPart, k, cv::flann::SearchParams(params_.checks));
    });
    // Lowe's second nearest: of another object (his 7.1), or of another physical point (strict);
    // with one object only the latter exists.
    bool byPoint = params_.second_nearest == "point" || set_.objectNames.size() < 2;
    const bool sizes = params_.size_check != "off" && scene.sizes_m.size() == size_t(n);
    const float maxLogSize = float(std::log(params_.size_tolerance));
    // A database feature whose physical size differs from the scene feature's is another thing.
    auto sizeDisagrees = [&](int i, int row) {
        if (!sizes || row < 0 || row >= objectRows_) return false;
        float a = scene.sizes_m[size_t(i)], b = sizes_m_[size_t(row)];
        return a > 0 && b > 0 && std::abs(std::log(a / b)) > maxLogSize;
    };
    const bool filterCandidates = params_.size_check == "candidates";
    for (int i = 0; i < n; ++i) {
        const int* id = idx.ptr<int>(i);
        const float* d2 = dist.ptr<float>(i);  // squared L2
        int at = 0;
        if (filterCandidates)
            while (at < k && id[at] >= 0 && sizeDisagrees(i, id[at])) ++at;
        if (at >= k) continue;
        int first = id[at];
        if (first < 0 || first >= objectRows_) continue;  // nearest to nothing, or to the arm
        float second = d2[k - 1];  // a lower bound when no other object is among the k: conservative
        for (int j = at + 1; j < k; ++j) {
            int c = id[j];
            if (c < 0) break;
            if (filterCandidates && sizeDisagrees(i, c)) continue;
            bool other = c >= objectRows_ ||
                         (byPoint ? set_.pointOf[size_t(c)] != set_.pointOf[size_t(first)]
                                  : set_.objectOf[size_t(c)] != set_.objectOf[size_t(first)]);
            if (other) {
                second = d2[j];
                break;
            }
        }
        double best = std::sqrt(double(d2[at]));
        double ratio = second > 0 ? best / std::sqrt(double(second)) : 1.0;
        r.nearestRow[size_t(i)] = first, r.nearestDistance[size_t(i)] = float(best), r.nearestRatio[size_t(i)] = float(ratio);
        if (ratio >= std::max(params_.ratio, params_.fit_ratio)) continue;
        if (params_.max_distance > 0 && best > params_.max_distance) continue;
        if (sizeDisagrees(i, first)) continue;
        if (ratio < params_.ratio) nearest[size_t(i)] = first, loose[size_t(i)] = first;
        else if (best <= params_.fit_distance) loose[size_t(i)] = first;
    }
}

// The learned view with the most matches (rank 0; rank 1 the next ...) and the matches to it.
static std::vector<Correspondence> viewMatches(const std::vector<Correspondence>& all,
                                               const std::vector<int64_t>& snapshotOf, int rank, int64_t* view) {
    std::map<int64_t, int> counts;
    for (const auto& c : all) ++counts[snapshotOf[size_t(c.row)]];
    std::vector<std::pair<int, int64_t>> order;
    for (auto [v, c] : counts) order.emplace_back(c, v);
    std::sort(order.begin(), order.end(), [](auto a, auto b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
    std::vector<Correspondence> out;
    if (size_t(rank) >= order.size()) return out;
    *view = order[size_t(rank)].second;
    for (const auto& c : all)
        if (snapshotOf[size_t(c.row)] == *view) out.push_back(c);
    return out;
}

// The ratio test's matches to one object, one per scene location and model location.
std::vector<Correspondence> Recognizer::objectMatches(const SceneFeatures& scene, const std::vector<int>& nearest,
                                                      const Recognition& r, int object, bool needDepth) const {
    std::vector<Correspondence> all;
    for (size_t i = 0; i < nearest.size(); ++i) {
        const int row = nearest[i];
        if (row < 0 || set_.objectOf[size_t(row)] != object) continue;
        if (needDepth && !(std::isfinite(set_.positions_m[size_t(row)].z()) && std::isfinite(scene.positions_m[i].z())))
            continue;
        all.push_back({int(i), row, r.nearestDistance[i]});
    }
    return params_.one_to_one ? oneToOne(std::move(all), scene.points, set_.keypoints, set_.snapshotOf, needDepth) : all;
}

void Recognizer::checkImage(const SceneFeatures& scene, const std::vector<Correspondence>& pairs, int tests,
                            Detection& d) const {
    d.viewMatches = int(pairs.size());
    const int need = std::max(4, params_.min_matches);
    if (d.viewMatches < need) {
        d.rejectedBecause = "too few matches in one view (" + std::to_string(d.viewMatches) + " < " + std::to_string(need) + ")";
        return;
    }
    const double px = scene.pixelScale;  // the thresholds are in the scene's working pixels
    std::vector<cv::Point2f> src, dst;
    for (const auto& c : pairs) src.push_back(set_.keypoints[size_t(c.row)]), dst.push_back(scene.points[size_t(c.scene)]);
    // The model is found at the tight threshold by locally optimised RANSAC (graph-cut LO, SPRT):
    // a scene is rarely exactly one plane (or the lens not exactly a pinhole), and a loose model
    // bends to fit the misfitting part too. Inliers are then those within ransac_px.
    cv::Mat mask;
    cv::Mat H = cv::findHomography(src, dst, cv::USAC_ACCURATE, params_.model_px * px, mask, 10000, 0.9999);
    if (H.empty()) {
        d.rejectedBecause = "no homography fits the matches";
        return;
    }
    // An inlier lies where the homography puts it and has the size it predicts: SIFT's scale is
    // covariant, and a chance match's scale ratio is anything.
    const bool sizes = scene.sizes_px.size() == scene.points.size();
    const double maxLogScale = std::log(params_.scale_tolerance);
    std::vector<double> e = reprojectionErrors(H, src, dst);
    // Closest first, so that of two scene features on one model point the one that fits is its inlier.
    std::vector<size_t> order(e.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return e[a] < e[b]; });
    std::set<std::pair<long, long>> modelUsed;
    for (size_t i : order) {
        if (!(e[i] < params_.ransac_px * px)) continue;
        const std::pair<long, long> at{std::lround(src[i].x * 4.f), std::lround(src[i].y * 4.f)};
        if (params_.one_to_one && !modelUsed.insert(at).second) continue;
        const size_t row = size_t(pairs[i].row);
        const float model = row < set_.sizes_px.size() ? set_.sizes_px[row] : 0.f;
        const float seen = sizes ? scene.sizes_px[size_t(pairs[i].scene)] : 0.f;
        if (model > 0 && seen > 0 && std::abs(std::log(seen / model / localScale(H, src[i]))) > maxLogScale) continue;
        d.inlierFeatures.push_back(pairs[i].scene), d.inlierViewPoints.push_back(src[i]);
    }
    d.inliers = int(d.inlierFeatures.size());
    d.homography = H;
    cv::Size sz = set_.imageSizeOf[size_t(pairs[0].row)];
    std::vector<cv::Point2f> corners{{0, 0}, {float(sz.width), 0}, {float(sz.width), float(sz.height)}, {0, float(sz.height)}};
    // A learned image is the object; a stereo snapshot is the whole camera frame, of which the
    // object is where its features are: their convex hull is its outline.
    if (set_.positions_m[size_t(pairs[0].row)].allFinite()) {
        std::vector<cv::Point2f> own;
        for (int r : rowsOfView_.at(d.view))
            if (set_.objectOf[size_t(r)] == d.objectIndex) own.push_back(set_.keypoints[size_t(r)]);
        if (own.size() >= 3) cv::convexHull(own, corners);
    }
    cv::perspectiveTransform(corners, d.corners, H);
    if (d.inliers < params_.min_homography_inliers) {
        d.rejectedBecause = "too few inliers (" + std::to_string(d.inliers) + " < " +
                            std::to_string(params_.min_homography_inliers) + ")";
        return;
    }
    HomographyLimits limits{params_.max_anisotropy, params_.max_perspective, params_.max_scale, params_.min_outline_px,
                            params_.min_inside};
    d.rejectedBecause = implausibleHomography(H, sz, scene.imageSize, px, limits);
    if (!d.rejectedBecause.empty()) return;
    const double area = outlineArea(clipToImage(d.corners, scene.imageSize));
    d.logNfa = logNfaHomography(d.viewMatches, d.inliers, params_.ransac_px * px, area, tests);
    if (d.logNfa > params_.max_log_nfa) {
        char text[160];
        std::snprintf(text, sizeof text, "the inliers could be chance: %d of %d matches, log10 NFA %.1f > %.1f",
                      d.inliers, d.viewMatches, d.logNfa, params_.max_log_nfa);
        d.rejectedBecause = text;
    }
}

void Recognizer::detectImageInstances(const SceneFeatures& scene, const std::vector<int>& nearest, const Recognition& r,
                                      Detection candidate, int tests, std::vector<Detection>& accepted,
                                      std::vector<Detection>& rejected) const {
    std::vector<Correspondence> remaining = objectMatches(scene, nearest, r, candidate.objectIndex, false);
    for (int instance = 0; instance < params_.max_instances; ++instance) {
        Detection d = candidate;
        auto pairs = viewMatches(remaining, set_.snapshotOf, 0, &d.view);
        checkImage(scene, pairs, tests, d);
        if (!d.rejectedBecause.empty()) {
            if (instance == 0) rejected.push_back(std::move(d));
            return;
        }
        // The next instance is sought among the matches this one does not explain.
        std::set<int> used(d.inlierFeatures.begin(), d.inlierFeatures.end());
        std::erase_if(remaining, [&](const Correspondence& c) {
            return used.count(c.scene) || cv::pointPolygonTest(d.corners, scene.points[size_t(c.scene)], false) >= 0;
        });
        accepted.push_back(std::move(d));
    }
}

// Two detections that claim one image region: the one with the stronger evidence keeps it.
static void arbitrate(std::vector<Detection>& detections, std::vector<Detection>& rejected, double maxOverlap) {
    std::stable_sort(detections.begin(), detections.end(), [](const Detection& a, const Detection& b) {
        return a.logNfa != b.logNfa ? a.logNfa < b.logNfa : a.inliers > b.inliers;
    });
    std::vector<Detection> kept;
    for (auto& d : detections) {
        const Detection* winner = nullptr;
        double overlap = 0;
        for (const auto& k : kept)
            if ((overlap = outlineOverlap(d.corners, k.corners)) > maxOverlap) {
                winner = &k;
                break;
            }
        if (!winner) {
            kept.push_back(std::move(d));
            continue;
        }
        char text[200];
        std::snprintf(text, sizeof text, "claims the region of '%s' (%.0f%% of the smaller outline), whose evidence is "
                      "stronger (log10 NFA %.1f, %d inliers against %.1f, %d)", winner->object.c_str(), 100 * overlap,
                      winner->logNfa, winner->inliers, d.logNfa, d.inliers);
        d.rejectedBecause = text;
        rejected.push_back(std::move(d));
    }
    detections = std::move(kept);
}

// Every image-learned view's layout, and what unrelated pictures give: the distances between the
// layouts of different objects (a fixed sample of pairs beyond 1,000 views keeps this quick).
void Recognizer::learnLayouts() {
    std::map<int64_t, int> objectOfView;
    for (size_t r = 0; r < set_.snapshotOf.size(); ++r) objectOfView.emplace(set_.snapshotOf[r], set_.objectOf[r]);
    for (const auto& [view, jpeg] : set_.pictureOf) {
        auto it = objectOfView.find(view);
        if (it == objectOfView.end()) continue;
        // A quarter-size decode (JPEG's own DCT scaling, a fraction of the cost): 16 x 16 cells need no more.
        const cv::Mat picture = cv::imdecode(jpeg, cv::IMREAD_REDUCED_GRAYSCALE_4);
        if (picture.empty()) continue;  // heft db check names it
        cv::Mat layout = layoutOf(picture);
        if (layout.empty()) continue;
        layouts_.push_back(layout);
        layoutObject_.push_back(it->second), layoutView_.push_back(view);
        layoutAspect_.push_back(double(picture.cols) / picture.rows);
    }
    set_.pictureOf.clear();  // the layouts are all that is needed of them
    constexpr size_t kAllPairsUpTo = 1000;
    unrelatedDistances_ = sortedPairDistances(
        size_t(layouts_.rows),
        [&](size_t i, size_t j) -> std::optional<float> {
            if (layoutObject_[i] == layoutObject_[j]) return std::nullopt;  // two views of one object are related
            return float(layoutDistance(layouts_.row(int(i)), layouts_.row(int(j))));
        },
        kAllPairsUpTo, 2014u);
}

std::optional<QuadParams> Recognizer::layoutQuads() const {
    if (!params_.layout || unrelatedDistances_.empty()) return std::nullopt;
    return QuadParams{params_.layout_min_area, params_.layout_max_corner_deg};
}

// A region of the photo that no feature detection explains may still be a learned picture whose
// features are too few or too alike (layout.h): the learned image whose layout is closest (of the
// right width over height) is its answer when unrelated pictures are rarely that close.
void Recognizer::detectByLayout(const SceneFeatures& scene, Recognition& r) const {
    if (scene.regions.empty() || unrelatedDistances_.empty()) return;
    const int tests = layouts_.rows * int(scene.regions.size());
    const double maxLogAspect = std::log(params_.layout_aspect_tolerance);
    std::vector<Detection> found;
    for (const LayoutRegion& region : scene.regions) {
        if (std::any_of(r.detections.begin(), r.detections.end(), [&](const Detection& d) {
                return d.corners.size() >= 3 && outlineOverlap(d.corners, region.outline) > params_.max_overlap;
            }))
            continue;
        int best = -1;
        double bestDistance = INFINITY;
        for (int i = 0; i < layouts_.rows; ++i) {
            if (std::abs(std::log(region.aspect / layoutAspect_[size_t(i)])) > maxLogAspect) continue;
            const double d = layoutDistance(region.layout, layouts_.row(i));
            if (d < bestDistance) bestDistance = d, best = i;
        }
        if (best < 0) continue;
        const size_t closer = size_t(std::upper_bound(unrelatedDistances_.begin(), unrelatedDistances_.end(), float(bestDistance)) -
                                     unrelatedDistances_.begin());
        Detection d;
        d.objectIndex = layoutObject_[size_t(best)], d.object = set_.objectNames[size_t(d.objectIndex)];
        d.view = layoutView_[size_t(best)];
        d.evidence = "layout";
        d.corners = region.outline;
        d.layoutDistance = bestDistance;
        d.logNfa = std::log10(double(tests) * double(std::max<size_t>(closer, 1)) / double(unrelatedDistances_.size()));
        if (d.logNfa > params_.max_log_nfa) {
            char text[200];
            std::snprintf(text, sizeof text, "layout: unrelated pictures come as close (distance %.3f; %zu of %zu pairs), "
                          "log10 NFA %.1f > %.1f", bestDistance, closer, unrelatedDistances_.size(), d.logNfa, params_.max_log_nfa);
            d.rejectedBecause = text;
            r.rejected.push_back(std::move(d));
            continue;
        }
        found.push_back(std::move(d));
    }
    // A frame's outer and inner outlines are one painting: at equal evidence the closer layout keeps it.
    std::stable_sort(found.begin(), found.end(), [](const Detection& a, const Detection& b) { return a.layoutDistance < b.layoutDistance; });
    arbitrate(found, r.rejected, params_.max_overlap);
    for (auto& d : found) r.detections.push_back(std::move(d));
}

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
                d.viewMatches = int(pairs.size()), d.rejectedBecause = "too few matches in one view (" +
                                                                       std::to_string(pairs.size()) + " < " +
                                                                       std::to_string(params_.min_matches) + ")";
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
        d.rejectedBecause.clear();
    }
    if (bestInliers >= 0 && d.inliers < params_.min_inliers) {
        d.rejectedBecause = "too few inliers of a rigid transform (" + std::to_string(d.inliers) + " < " +
                            std::to_string(params_.min_inliers) + ")";
    } else if (bestInliers < 0 && d.rejectedBecause.empty()) {
        d.rejectedBecause = "no rigid transform fits the matches";
    } else if (bestInliers >= 0 && d.logNfa > params_.max_log_nfa) {
        char text[160];
        std::snprintf(text, sizeof text, "the inliers could be chance: %d of %d matches, log10 NFA %.1f > %.1f",
                      d.inliers, d.viewMatches, d.logNfa, params_.max_log_nfa);
        d.rejectedBecause = text;
    }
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
    trial.rejectedBecause.clear();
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
    for (int i = 0; i < scene.descriptors.rows; ++i) {
        if (recognized[size_t(i)] >= 0) continue;
        float best = INFINITY;
        const float* sd = scene.descriptors.ptr<float>(i);
        if (stereo) {
            const Eigen::Vector3f& q = scene.positions_m[size_t(i)];
            if (!q.allFinite() || (q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
            for (size_t k = 0; k < rows.size(); ++k)
                if ((placed[k] - q).squaredNorm() < tol2)
                    best = std::min(best, cv::hal::normL2Sqr_(sd, set_.descriptors.ptr<float>(rows[k]), set_.descriptors.cols));
        } else {
            cv::Point2f q = scene.points[size_t(i)];
            for (size_t k = 0; k < rows.size(); ++k) {
                cv::Point2f e = projected[k] - q;
                if (e.dot(e) < tol2)
                    best = std::min(best, cv::hal::normL2Sqr_(sd, set_.descriptors.ptr<float>(rows[k]), set_.descriptors.cols));
            }
        }
        if (best <= maxDescriptor2) recognized[size_t(i)] = d.objectIndex, ++d.topDownMatches;
    }
}

Recognition Recognizer::recognize(const SceneFeatures& scene) const {
    if (scene.descriptors.rows != int(scene.points.size()))
        throw Error("recognition: descriptors and points differ in number");
    bool stereo = !scene.positions_m.empty();
    if (stereo && scene.positions_m.size() != scene.points.size())
        throw Error("recognition: 3D positions and points differ in number");
    Recognition r;
    auto t0 = std::chrono::steady_clock::now();
    std::vector<int> nearest, loose;
    matchAll(scene, nearest, loose, r);
    r.matchedObject.assign(nearest.size(), -1);
    r.confirmedObject.assign(nearest.size(), -1);
    std::vector<int> votes(set_.objectNames.size(), 0);
    for (size_t i = 0; i < nearest.size(); ++i)
        if (nearest[i] >= 0) r.matchedObject[i] = set_.objectOf[size_t(nearest[i])], ++votes[size_t(r.matchedObject[i])];
    r.match_ms = msSince(t0);
    auto t1 = std::chrono::steady_clock::now();
    // Multiple testing: every object with enough matches is a hypothesis the scene is tried for.
    int tests = 0;
    for (int v : votes) tests += v >= params_.min_matches;
    const bool looser = stereo && params_.fit_ratio > params_.ratio;
    // The scene's chances for the rigid check's false alarms, once per frame and only when needed.
    std::optional<RigidChance> chance;
    if (stereo && std::any_of(votes.begin(), votes.end(), [&](int v) { return v >= std::min(params_.min_matches, params_.min_ratio_inliers); }))
        chance.emplace(scene.positions_m, params_.ransac_m);
    for (size_t o = 0; o < votes.size(); ++o) {
        if (votes[o] == 0) continue;
        Detection d;
        d.object = set_.objectNames[o], d.objectIndex = int(o), d.matches = votes[o];
        if (stereo) {
            if (votes[o] >= params_.min_matches) checkRigid(scene, objectMatches(scene, nearest, r, int(o), true), *chance, tests, d);
            else d.rejectedBecause = "too few matches (" + std::to_string(votes[o]) + " < " + std::to_string(params_.min_matches) + ")";
            if (!d.rejectedBecause.empty() && looser && votes[o] >= params_.min_ratio_inliers)
                checkRigidWithLooserMatches(scene, objectMatches(scene, loose, r, int(o), true), nearest, r.nearestRatio,
                                            *chance, tests, d);
            if (!d.rejectedBecause.empty()) {
                r.rejected.push_back(std::move(d));
                continue;
            }
            r.detections.push_back(std::move(d));
            findFurtherRigidInstances(scene, objectMatches(scene, nearest, r, int(o), true), *chance, tests, r.detections);
        } else if (votes[o] < params_.min_matches) {
            d.rejectedBecause = "too few matches (" + std::to_string(votes[o]) + " < " + std::to_string(params_.min_matches) + ")";
            r.rejected.push_back(std::move(d));
        } else {
            detectImageInstances(scene, nearest, r, std::move(d), tests, r.detections, r.rejected);
        }
    }
    if (!stereo) arbitrate(r.detections, r.rejected, params_.max_overlap);
    if (!stereo && params_.layout) detectByLayout(scene, r);
    for (const auto& d : r.detections)
        for (int i : d.inlierFeatures) r.confirmedObject[size_t(i)] = d.objectIndex;
    auto byInliers = [](const Detection& a, const Detection& b) { return a.inliers != b.inliers ? a.inliers > b.inliers : a.matches > b.matches; };
    std::sort(r.detections.begin(), r.detections.end(), byInliers);
    std::sort(r.rejected.begin(), r.rejected.end(), byInliers);
    // The best detection claims its features first.
    r.recognizedObject.assign(nearest.size(), -1);
    for (auto& d : r.detections) {
        for (int i : d.inlierFeatures)
            if (r.recognizedObject[size_t(i)] < 0) r.recognizedObject[size_t(i)] = d.objectIndex;
        if (params_.top_down) matchTopDown(scene, d, r.recognizedObject);
    }
    // Where no pose speaks, Lowe's ratio test (with the size check) is the answer.
    std::vector<uint8_t> vetoed(nearest.size(), 0);
    if (params_.pose_veto) vetoContradictedMatches(scene, nearest, r, vetoed);
    for (size_t i = 0; i < nearest.size(); ++i)
        if (r.recognizedObject[i] < 0 && !vetoed[i]) r.recognizedObject[i] = r.matchedObject[i];
    r.geometry_ms = msSince(t1);
    return r;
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

const Recognizer& RecognizerCache::get(const db::ObjectDatabase& database) {
    int64_t revision = database.revision();
    if (!recognizer_ || path_ != database.path() || revision != revision_) {
        const IndexFile file = indexFileBeside(database.path(), revision);
        recognizer_ = std::make_unique<Recognizer>(database.objectFeatures(), params_, &file);
        path_ = database.path(), revision_ = revision;
        ++builds_;
    }
    return *recognizer_;
}

}  // namespace heft
