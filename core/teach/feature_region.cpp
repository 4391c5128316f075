#include "core/teach/feature_region.h"

#include <algorithm>
#include <cmath>

namespace heft {

void RegionParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_REGION_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void RegionParams::validate() const {
    const std::string prefix = "region.";
    HEFT_REGION_PARAMS(HEFT_PARAM_CHECK)
}

namespace {

// Bounds of projected points, grown and clipped; integer pixels that hold every projection.
cv::Rect boundingRect(double uMin, double vMin, double uMax, double vMax, int margin, cv::Size image) {
    int x0 = int(std::floor(uMin)) - margin, y0 = int(std::floor(vMin)) - margin;
    int x1 = int(std::ceil(uMax)) + margin + 1, y1 = int(std::ceil(vMax)) + margin + 1;
    x0 = std::clamp(x0, 0, image.width), x1 = std::clamp(x1, 0, image.width);
    y0 = std::clamp(y0, 0, image.height), y1 = std::clamp(y1, 0, image.height);
    if (x1 <= x0 || y1 <= y0) return {};
    return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

std::optional<StereoRegions> projectBox(const StereoCalibration& c, const Eigen::AlignedBox3d& box, int marginPx) {
    constexpr double kMinDepth_m = 0.01;
    if (box.isEmpty() || box.min().z() < kMinDepth_m) return std::nullopt;
    const double inf = std::numeric_limits<double>::infinity();
    double lu0 = inf, lu1 = -inf, ru0 = inf, ru1 = -inf, v0 = inf, v1 = -inf;
    for (int k = 0; k < 8; ++k) {
        Eigen::Vector3d p = box.corner(Eigen::AlignedBox3d::CornerType(k));
        double lu = c.fx() * p.x() / p.z() + c.cxLeft();
        double ru = c.fx() * (p.x() - c.baseline_m()) / p.z() + c.cxRight();
        double v = c.fy() * p.y() / p.z() + c.cy();
        lu0 = std::min(lu0, lu), lu1 = std::max(lu1, lu);
        ru0 = std::min(ru0, ru), ru1 = std::max(ru1, ru);
        v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    // Rectified rows are shared, so both rectangles span the same rows.
    return StereoRegions{boundingRect(lu0, v0, lu1, v1, marginPx, c.imageSize()),
                         boundingRect(ru0, v0, ru1, v1, marginPx, c.imageSize())};
}

std::optional<StereoRegions> gripperRegions(const RegionParams& p, const StereoCalibration& calibration,
                                            const Eigen::Isometry3d& worldFromCamera,
                                            const Eigen::Vector3d& gripper_world, double armSpeed_mps,
                                            bool pairedAtMeasuredOffset) {
    const double latency_s = pairedAtMeasuredOffset ? std::min(p.live_latency_s, p.latency_s) : p.latency_s;
    const double half = p.reach_m + std::max(0.0, armSpeed_mps) * latency_s;
    Eigen::AlignedBox3d box_camera;
    const Eigen::Isometry3d cameraFromWorld = worldFromCamera.inverse();
    for (int k = 0; k < 8; ++k) {
        Eigen::Vector3d corner = gripper_world + Eigen::Vector3d((k & 1) ? half : -half, (k & 2) ? half : -half,
                                                                 (k & 4) ? half : -half);
        box_camera.extend(cameraFromWorld * corner);
    }
    return projectBox(calibration, box_camera, p.margin_px);
}

}  // namespace heft
