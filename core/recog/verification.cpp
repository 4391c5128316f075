#include "core/recog/verification.h"

#include "core/recog/pair_distances.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

namespace heft {

namespace {

// A quarter pixel: OpenCV's repeated keypoints share their position exactly; this also joins
// positions that differ by rounding.
std::pair<long, long> locationKey(cv::Point2f p) { return {std::lround(p.x * 4.f), std::lround(p.y * 4.f)}; }

cv::Matx22d jacobian(const cv::Mat& H, cv::Point2f p) {
    const double x = p.x, y = p.y;
    const double w = H.at<double>(2, 0) * x + H.at<double>(2, 1) * y + H.at<double>(2, 2);
    const double u = (H.at<double>(0, 0) * x + H.at<double>(0, 1) * y + H.at<double>(0, 2)) / w;
    const double v = (H.at<double>(1, 0) * x + H.at<double>(1, 1) * y + H.at<double>(1, 2)) / w;
    const double g0 = H.at<double>(2, 0), g1 = H.at<double>(2, 1);
    return cv::Matx22d((H.at<double>(0, 0) - u * g0) / w, (H.at<double>(0, 1) - u * g1) / w,
                       (H.at<double>(1, 0) - v * g0) / w, (H.at<double>(1, 1) - v * g1) / w);
}

std::vector<cv::Point2f> hull(const std::vector<cv::Point2f>& points) {
    std::vector<cv::Point2f> h;
    if (points.size() >= 3) cv::convexHull(points, h);
    return h;
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(digits);
    s << v;
    return s.str();
}

}  // namespace

std::vector<Correspondence> oneToOne(std::vector<Correspondence> pairs, const std::vector<cv::Point2f>& scenePoints,
                                     std::span<const cv::Point2f> rowPoints, std::span<const int64_t> rowView,
                                     bool modelSideToo) {
    std::stable_sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.distance < b.distance; });
    std::set<std::pair<long, long>> sceneUsed;
    std::set<std::tuple<int64_t, long, long>> modelUsed;
    std::vector<Correspondence> kept;
    for (const auto& c : pairs) {
        auto s = locationKey(scenePoints[size_t(c.scene)]);
        auto m = locationKey(rowPoints[size_t(c.row)]);
        auto mk = std::make_tuple(rowView[size_t(c.row)], m.first, m.second);
        if (sceneUsed.count(s) || (modelSideToo && modelUsed.count(mk))) continue;
        sceneUsed.insert(s), modelUsed.insert(mk);
        kept.push_back(c);
    }
    // Back in scene order: what samples RANSAC draws should not depend on descriptor distances.
    std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.scene != b.scene ? a.scene < b.scene : a.row < b.row; });
    return kept;
}

double localScale(const cv::Mat& H, cv::Point2f p) { return std::sqrt(std::abs(cv::determinant(jacobian(H, p)))); }

std::string implausibleHomography(const cv::Mat& H, cv::Size model, cv::Size scene, double scenePixelScale,
                                  const HomographyLimits& limits) {
    const float w = float(model.width), h = float(model.height);
    const std::vector<cv::Point2f> corners{{0, 0}, {w, 0}, {w, h}, {0, h}};
    std::vector<cv::Point2f> outline;
    cv::perspectiveTransform(corners, outline, H);
    // Every corner in front of the camera (w > 0) and the outline not folded over.
    for (const auto& c : corners)
        if (H.at<double>(2, 0) * c.x + H.at<double>(2, 1) * c.y + H.at<double>(2, 2) <= 0)
            return "the homography puts part of the view behind the camera";
    if (!cv::isContourConvex(outline) || cv::determinant(jacobian(H, {w / 2, h / 2})) <= 0)
        return "the homography folds the view over (not a physical pose)";
    double lo = INFINITY, hi = 0;
    for (const auto& c : corners) {
        double s = localScale(H, c);
        lo = std::min(lo, s), hi = std::max(hi, s);
    }
    if (hi / std::max(lo, 1e-12) > limits.maxPerspective)
        return "the perspective makes one part of the view " + fixed(hi / std::max(lo, 1e-12), 1) +
               "x larger than another (at most " + fixed(limits.maxPerspective, 1) + ")";
    cv::Matx22d J = jacobian(H, {w / 2, h / 2});
    cv::Mat sv;
    cv::SVD::compute(cv::Mat(J), sv, cv::SVD::NO_UV);
    const double anisotropy = sv.at<double>(0) / std::max(sv.at<double>(1), 1e-12);
    if (anisotropy > limits.maxAnisotropy)
        return "the view is stretched " + fixed(anisotropy, 1) + "x more one way than the other (at most " +
               fixed(limits.maxAnisotropy, 1) + ")";
    const double scale = std::sqrt(std::abs(cv::determinant(J)));
    if (scale > limits.maxScale || scale < 1 / limits.maxScale)
        return "the view appears at " + fixed(scale, 3) + "x its learned size (within 1/" + fixed(limits.maxScale, 0) +
               " .. " + fixed(limits.maxScale, 0) + ")";
    const double area = outlineArea(outline);
    const double side_px = std::sqrt(area) / scenePixelScale;
    if (side_px < limits.minOutline_px)
        return "the outline is " + fixed(side_px, 1) + " px across (at least " + fixed(limits.minOutline_px, 0) + ")";
    const double inside = outlineArea(clipToImage(outline, scene)) / std::max(area, 1e-9);
    if (inside < limits.minInside)
        return "only " + fixed(100 * inside, 0) + "% of the outline lies inside the image (at least " +
               fixed(100 * limits.minInside, 0) + "%)";
    return {};
}

double logNfaHomography(int n, int k, double radius_px, double area_px2, int tests) {
    if (k < 4 || n < k) return INFINITY;
    const double p = std::min(1.0, M_PI * radius_px * radius_px / std::max(area_px2, 1e-9));
    return std::log10(std::max(1, tests)) + std::log10(std::max(1, n - 4)) + log10Binomial(n, k) +
           log10Binomial(k, 4) + (k - 4) * std::log10(p);
}

double outlineArea(const std::vector<cv::Point2f>& outline) {
    return outline.size() < 3 ? 0.0 : std::abs(cv::contourArea(outline));
}

static double intersectionArea(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
    auto ha = hull(a), hb = hull(b);
    if (ha.size() < 3 || hb.size() < 3) return 0;
    std::vector<cv::Point2f> common;
    return std::max(0.0f, cv::intersectConvexConvex(ha, hb, common, true));
}

double outlineOverlap(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
    double smaller = std::min(outlineArea(hull(a)), outlineArea(hull(b)));
    return smaller > 0 ? intersectionArea(a, b) / smaller : 0.0;
}

double outlineIoU(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
    double inter = intersectionArea(a, b);
    double uni = outlineArea(hull(a)) + outlineArea(hull(b)) - inter;
    return uni > 0 ? inter / uni : 0.0;
}

std::vector<cv::Point2f> clipToImage(const std::vector<cv::Point2f>& outline, cv::Size image) {
    const float w = float(image.width), h = float(image.height);
    std::vector<cv::Point2f> rect{{0, 0}, {w, 0}, {w, h}, {0, h}}, common;
    auto ho = hull(outline);
    if (ho.size() < 3) return {};
    if (cv::intersectConvexConvex(ho, rect, common, true) <= 0) return {};
    return common;
}

}  // namespace heft
