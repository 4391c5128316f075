// The image path of Recognizer: a homography per candidate view, its evidence tests, further
// instances, and the global-layout regions (core/recog/layout.h).
#include "core/recog/recognizer.h"

#include "core/error.h"
#include "core/recog/acceptance/acceptance_test.h"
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
#include <opencv2/imgcodecs.hpp>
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

// Squared L2 between row i of the scene's (float) descriptors and row j of the database's (bytes or float).
float squaredDistance(const cv::Mat& scene, int i, const cv::Mat& database, int j) {
    return database.type() == CV_8U ? descriptorDistanceSq(scene.ptr<float>(i), database.ptr<unsigned char>(j))
                                    : descriptorDistanceSq(scene.ptr<float>(i), database.ptr<float>(j));
}

std::vector<double> reprojectionErrors(const cv::Mat& H, const std::vector<cv::Point2f>& src,
                                       const std::vector<cv::Point2f>& dst) {
    std::vector<cv::Point2f> proj;
    cv::perspectiveTransform(src, proj, H);
    std::vector<double> e(src.size());
    for (size_t i = 0; i < src.size(); ++i) e[i] = cv::norm(proj[i] - dst[i]);
    return e;
}

}  // namespace

void Recognizer::checkImage(const SceneFeatures& scene, const std::vector<Correspondence>& pairs, int tests,
                            Detection& d) const {
    d.viewMatches = int(pairs.size());
    const int need = std::max(4, params_.min_matches);
    if (d.viewMatches < need) {
        reject(d, kStageMatches, "too few matches in one view (" + std::to_string(d.viewMatches) + " < " + std::to_string(need) + ")");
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
        reject(d, kStageFit, "no homography fits the matches");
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
    runAcceptance(imageAcceptanceTests(), d, {scene, params_, sz, tests});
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

// In a large library the ratio test fails features that are an object's own: their second
// nearest is a look-alike of another object (a neighbouring tile of the same painting, a sibling
// product's shared artwork), nearly as close. An object with some evidence (recog.second_look_votes
// ratio-test matches) and no detection is looked at again with Lowe's test between two images: a
// scene feature whose nearest in the whole database is the object's also matches it when, in
// that learned view, its nearest feature is nearer than the next by recog.ratio. Whether the
// other object is the better answer is then for the geometry and the arbitration to say; each
// second look is one more hypothesis for the false alarms. Measured in docs/results.md (off by
// default: it finds more of a library's small references and more of the grocery products, and
// as many more siblings on the shelves, until siblings compete).
void Recognizer::secondLook(const SceneFeatures& scene, const std::vector<int>& nearest, const std::vector<int>& votes,
                            int tests, Recognition& r) const {
    std::vector<int> objects;
    for (size_t o = 0; o < votes.size(); ++o)
        if (votes[o] >= params_.second_look_votes &&
            std::none_of(r.detections.begin(), r.detections.end(), [&](const Detection& d) { return d.objectIndex == int(o); }))
            objects.push_back(int(o));
    if (objects.empty()) return;
    const int looks = tests + int(objects.size());
    const float ratio2 = float(params_.ratio * params_.ratio);
    const int n = int(nearest.size());
    Recognition look;  // what objectMatches reads of a recognition: each match's distance
    look.nearestDistance.assign(size_t(n), INFINITY);
    for (int o : objects) {
        std::vector<int> matched(size_t(n), -1);
        int count = 0;
        for (int i = 0; i < n; ++i) {
            if (nearest[size_t(i)] >= 0) {  // the ratio test's answer stands
                if (set_.objectOf[size_t(nearest[size_t(i)])] == o)
                    matched[size_t(i)] = nearest[size_t(i)], look.nearestDistance[size_t(i)] = r.nearestDistance[size_t(i)], ++count;
                continue;
            }
            // The object's feature is the nearest of all (the ratio test failed it against another's).
            const int first = r.nearestRow[size_t(i)];
            if (first < 0 || set_.objectOf[size_t(first)] != o) continue;
            // Lowe's two-image test against the learned view the neighbour is of, exactly: its
            // nearest and next nearest feature (a small view's next is rarely among the k).
            const auto view = rowsOfView_.find(set_.snapshotOf[size_t(first)]);
            if (view == rowsOfView_.end()) continue;
            int best = -1;
            float nearestInView = INFINITY, nextInView = INFINITY;
            for (int row : view->second) {
                const float e = squaredDistance(scene.descriptors, i, set_.descriptors, row);
                if (e < nearestInView) nextInView = nearestInView, nearestInView = e, best = row;
                else if (e < nextInView) nextInView = e;
            }
            // A view of one feature has no next nearest to be unambiguous against.
            if (best < 0 || !std::isfinite(nextInView) || !(nearestInView < ratio2 * nextInView)) continue;
            const float distance = std::sqrt(nearestInView);
            if (params_.max_distance > 0 && distance > params_.max_distance) continue;
            matched[size_t(i)] = best, look.nearestDistance[size_t(i)] = distance, ++count;
        }
        if (count < std::max(params_.min_matches, votes[size_t(o)] + 1)) continue;  // nothing new to look at
        Detection d;
        d.object = set_.objectNames[size_t(o)], d.objectIndex = o, d.matches = count;
        std::vector<Detection> found, refused;
        detectImageInstances(scene, matched, look, std::move(d), looks, found, refused);
        if (found.empty()) continue;
        std::erase_if(r.rejected, [&](const Detection& x) { return x.objectIndex == o && x.evidence == "features"; });
        for (auto& f : found) r.detections.push_back(std::move(f));
    }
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
        layouts_.layouts.push_back(layout);
        layouts_.object.push_back(it->second), layouts_.view.push_back(view);
        layouts_.aspect.push_back(double(picture.cols) / picture.rows);
    }
    constexpr size_t kAllPairsUpTo = 1000;
    layouts_.unrelatedDistances = sortedPairDistances(
        size_t(layouts_.layouts.rows),
        [&](size_t i, size_t j) -> std::optional<float> {
            if (layouts_.object[i] == layouts_.object[j]) return std::nullopt;  // two views of one object are related
            return float(layoutDistance(layouts_.layouts.row(int(i)), layouts_.layouts.row(int(j))));
        },
        kAllPairsUpTo, 2014u);
}

std::optional<QuadParams> Recognizer::layoutQuads() const {
    if (!params_.layout || layouts_.unrelatedDistances.empty()) return std::nullopt;
    return QuadParams{params_.layout_min_area, params_.layout_max_corner_deg};
}

// A region of the photo that no feature detection explains may still be a learned picture whose
// features are too few or too alike (layout.h): the learned image whose layout is closest (of the
// right width over height) is its answer when unrelated pictures are rarely that close.
void Recognizer::detectByLayout(const SceneFeatures& scene, Recognition& r) const {
    if (scene.regions.empty() || layouts_.unrelatedDistances.empty()) return;
    const int tests = layouts_.layouts.rows * int(scene.regions.size());
    const double maxLogAspect = std::log(params_.layout_aspect_tolerance);
    std::vector<Detection> found;
    for (const LayoutRegion& region : scene.regions) {
        if (std::any_of(r.detections.begin(), r.detections.end(), [&](const Detection& d) {
                return d.corners.size() >= 3 && outlineOverlap(d.corners, region.outline) > params_.max_overlap;
            }))
            continue;
        int best = -1;
        double bestDistance = INFINITY;
        for (int i = 0; i < layouts_.layouts.rows; ++i) {
            if (std::abs(std::log(region.aspect / layouts_.aspect[size_t(i)])) > maxLogAspect) continue;
            const double d = layoutDistance(region.layout, layouts_.layouts.row(i));
            if (d < bestDistance) bestDistance = d, best = i;
        }
        if (best < 0) continue;
        const size_t closer = size_t(std::upper_bound(layouts_.unrelatedDistances.begin(), layouts_.unrelatedDistances.end(), float(bestDistance)) -
                                     layouts_.unrelatedDistances.begin());
        Detection d;
        d.objectIndex = layouts_.object[size_t(best)], d.object = set_.objectNames[size_t(d.objectIndex)];
        d.view = layouts_.view[size_t(best)];
        d.evidence = "layout";
        d.corners = region.outline;
        d.layoutDistance = bestDistance;
        d.logNfa = std::log10(double(tests) * double(std::max<size_t>(closer, 1)) / double(layouts_.unrelatedDistances.size()));
        if (d.logNfa > params_.max_log_nfa) {
            char text[200];
            std::snprintf(text, sizeof text, "layout: unrelated pictures come as close (distance %.3f; %zu of %zu pairs), "
                          "log10 NFA %.1f > %.1f", bestDistance, closer, layouts_.unrelatedDistances.size(), d.logNfa, params_.max_log_nfa);
            reject(d, kStageLayout, text);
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

}  // namespace heft
