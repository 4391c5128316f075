#include "core/rgbd/object_mask.h"

#include "core/error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace heft {

namespace {
constexpr double kTopPercentile = 0.97;  // of the cluster's heights: its top, robust to stray points
constexpr double kTopBand_m = 0.01;      // points this close to the top height are the top
}  // namespace

std::string ProjectedMask::how() const {
    return std::to_string(projectedPoints) + " points projected, each drawn as a disc of " +
           std::to_string(discRadius_px) + " px, closed with a " + std::to_string(2 * closing_px + 1) +
           " px ellipse, inner holes filled";
}

ProjectedMask projectClusterMask(const Cloud& cloud, const std::vector<uint32_t>& labels, uint32_t cluster,
                                 const Eigen::Isometry3d& T, const CameraIntrinsics2& cam, double depthFocal_px) {
    ProjectedMask out;
    out.mask = cv::Mat::zeros(cam.size, CV_8UC1);
    double meanDepth = 0;
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < cloud.xyz.size() && i < labels.size(); ++i) {
        if (labels[i] != cluster || !cloud.xyz[i].allFinite()) continue;
        Eigen::Vector3d p = T * cloud.xyz[i].cast<double>();
        if (p.z() <= 0) continue;
        int u = int(std::lround(cam.fx * p.x() / p.z() + cam.cx)), v = int(std::lround(cam.fy * p.y() / p.z() + cam.cy));
        if (u < 0 || v < 0 || u >= cam.size.width || v >= cam.size.height) continue;
        pts.emplace_back(u, v);
        meanDepth += p.z();
    }
    if (pts.empty())
        throw Error("cluster " + std::to_string(cluster) + ": no point projects into the camera image; its mask is empty");
    out.projectedPoints = int(pts.size());
    // Neighbouring depth pixels land this far apart in the camera (ratio of focal lengths), the
    // disc covers half of it from each side, the closing the rest (holes in the cloud included).
    double gap = cam.fx / depthFocal_px;
    out.discRadius_px = std::max(1, int(std::ceil(gap)));
    out.closing_px = std::max(2, int(std::ceil(3 * gap)));
    for (const auto& p : pts) cv::circle(out.mask, p, out.discRadius_px, 255, cv::FILLED);
    cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * out.closing_px + 1, 2 * out.closing_px + 1));
    cv::morphologyEx(out.mask, out.mask, cv::MORPH_CLOSE, k);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(out.mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out.mask, contours, -1, 255, cv::FILLED);
    out.box = cv::boundingRect(out.mask);
    return out;
}

cv::Point2f objectCentreInImage(const Cloud& cloud, const std::vector<uint32_t>& labels, uint32_t cluster,
                                const std::array<double, 4>& plane, const Eigen::Isometry3d& T,
                                const CameraIntrinsics2& cam, const cv::Mat& mask) {
    Eigen::Vector3d n(plane[0], plane[1], plane[2]);
    double norm = n.norm();
    std::vector<std::pair<double, Eigen::Vector3d>> pts;  // height above the plane, point
    for (size_t i = 0; i < cloud.xyz.size() && i < labels.size(); ++i) {
        if (labels[i] != cluster || !cloud.xyz[i].allFinite()) continue;
        Eigen::Vector3d p = cloud.xyz[i].cast<double>();
        pts.emplace_back(norm > 0 ? std::abs(n.dot(p) + plane[3]) / norm : 0.0, p);
    }
    if (!pts.empty()) {
        std::vector<double> heights;
        for (const auto& hp : pts) heights.push_back(hp.first);
        auto at = heights.begin() + std::ptrdiff_t(kTopPercentile * double(heights.size() - 1));
        std::nth_element(heights.begin(), at, heights.end());
        double top = *at;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int count = 0;
        for (const auto& [h, p] : pts)
            if (std::abs(h - top) <= kTopBand_m) sum += p, ++count;  // strays far above left out
        Eigen::Vector3d c = T * (sum / count);
        if (c.z() > 0) return {float(cam.fx * c.x() / c.z() + cam.cx), float(cam.fy * c.y() / c.z() + cam.cy)};
    }
    cv::Moments m = cv::moments(mask, true);
    return m.m00 > 0 ? cv::Point2f(float(m.m10 / m.m00), float(m.m01 / m.m00)) : cv::Point2f(0, 0);
}

}  // namespace heft
