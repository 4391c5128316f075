#include "core/recog/layout.h"

#include "core/recog/verification.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace heft {

namespace {
constexpr double kWorkingSide_px = 512;      // quadrilaterals are outlines: a coarse image finds them
constexpr double kCanny[] = {20, 40, 80};    // low thresholds; high = 2.5 x: faint frames and strong ones
constexpr double kPolygonTolerance = 0.04;   // of the perimeter, for approxPolyDP
constexpr double kHullFill = 0.85;           // the quadrilateral covers this much of its contour's hull
constexpr double kDuplicateIoU = 0.9;

cv::Mat grey(const cv::Mat& image) {
    cv::Mat g;
    if (image.channels() == 3) cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
    else if (image.channels() == 4) cv::cvtColor(image, g, cv::COLOR_BGRA2GRAY);
    else g = image;
    if (g.depth() != CV_8U) g.convertTo(g, CV_8U);
    return g;
}

// Corners top-left, top-right, bottom-right, bottom-left.
std::vector<cv::Point2f> ordered(std::vector<cv::Point2f> q) {
    std::sort(q.begin(), q.end(), [](cv::Point2f a, cv::Point2f b) { return a.y < b.y; });
    if (q[0].x > q[1].x) std::swap(q[0], q[1]);
    if (q[2].x < q[3].x) std::swap(q[2], q[3]);
    return q;
}

bool nearlyRectangular(const std::vector<cv::Point>& p, double maxDeviation_deg) {
    const double maxCos = std::sin(maxDeviation_deg * CV_PI / 180);
    for (size_t i = 0; i < 4; ++i) {
        cv::Point2f u = p[(i + 1) % 4] - p[i], v = p[(i + 3) % 4] - p[i];
        if (std::abs(u.dot(v)) > maxCos * cv::norm(u) * cv::norm(v)) return false;
    }
    return true;
}
}  // namespace

cv::Mat layoutOf(const cv::Mat& picture) {
    if (picture.cols < 10 || picture.rows < 10) return {};
    const int mx = picture.cols / 10, my = picture.rows / 10;
    cv::Mat cells;
    cv::resize(grey(picture(cv::Rect(mx, my, picture.cols - 2 * mx, picture.rows - 2 * my))), cells,
               cv::Size(kLayoutSide, kLayoutSide), 0, 0, cv::INTER_AREA);
    cells.convertTo(cells, CV_32F);
    cv::Scalar mean, sd;
    cv::meanStdDev(cells, mean, sd);
    if (sd[0] < 0.5) return {};  // under half a grey level: nothing to compare
    cv::Mat layout = (cells - mean[0]) / sd[0];
    return layout.reshape(1, 1).clone();
}

double layoutDistance(const cv::Mat& a, const cv::Mat& b) { return 1 - a.dot(b) / double(a.cols); }

std::vector<std::vector<cv::Point2f>> quadProposals(const cv::Mat& image, const QuadParams& params) {
    std::vector<std::vector<cv::Point2f>> out;
    if (image.empty()) return out;
    const double s = std::min(1.0, kWorkingSide_px / std::max(image.cols, image.rows));
    cv::Mat g;
    cv::resize(grey(image), g, cv::Size(), s, s, cv::INTER_AREA);
    cv::GaussianBlur(g, g, cv::Size(5, 5), 0);
    const double area = double(g.cols) * g.rows;
    for (double low : kCanny) {
        cv::Mat edges;
        cv::Canny(g, edges, low, 2.5 * low);
        cv::dilate(edges, edges, cv::Mat());  // close the small gaps of a frame's edge
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(edges, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
        for (const auto& c : contours) {
            std::vector<cv::Point> hull, poly;
            cv::convexHull(c, hull);
            const double a = cv::contourArea(hull);
            if (a < params.minAreaFraction * area || a > 0.95 * area) continue;
            cv::approxPolyDP(hull, poly, kPolygonTolerance * cv::arcLength(hull, true), true);
            if (poly.size() != 4 || !cv::isContourConvex(poly) || cv::contourArea(poly) < kHullFill * a) continue;
            if (!nearlyRectangular(poly, params.maxCornerDeviation_deg)) continue;
            std::vector<cv::Point2f> q;
            for (const auto& p : poly) q.push_back(cv::Point2f(p) * float(1 / s));
            q = ordered(q);
            if (std::none_of(out.begin(), out.end(), [&](const auto& o) { return outlineIoU(o, q) > kDuplicateIoU; }))
                out.push_back(std::move(q));
        }
    }
    return out;
}

std::vector<LayoutRegion> layoutRegions(const cv::Mat& image, const QuadParams& params) {
    std::vector<LayoutRegion> out;
    auto quads = quadProposals(image, params);
    if (quads.empty()) return out;
    // 16 x 16 cells need no more than the working size: each region is rectified from it.
    const double s = std::min(1.0, kWorkingSide_px / std::max(image.cols, image.rows));
    cv::Mat small;
    cv::resize(image, small, cv::Size(), s, s, cv::INTER_AREA);
    for (auto& q : quads) {
        std::vector<cv::Point2f> at;
        for (const auto& p : q) at.push_back(p * float(s));
        const float w = float(cv::norm(at[1] - at[0]) + cv::norm(at[2] - at[3])) / 2;
        const float h = float(cv::norm(at[3] - at[0]) + cv::norm(at[2] - at[1])) / 2;
        const std::vector<cv::Point2f> target{{0, 0}, {w, 0}, {w, h}, {0, h}};
        cv::Mat rectified;
        cv::warpPerspective(small, rectified, cv::getPerspectiveTransform(at, target), cv::Size(int(w), int(h)));
        LayoutRegion r{std::move(q), layoutOf(rectified), double(w) / double(h)};
        if (!r.layout.empty()) out.push_back(std::move(r));
    }
    return out;
}

}  // namespace heft
