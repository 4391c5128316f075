#pragma once
// A rectified stereo pair: shared focal length and image row geometry, a horizontal baseline.
// Reads raw calibrations and rectifies them: OpenCV's stereo YAML (M1 D1 M2 D2 R T, in one file
// or the sample's intrinsics.yml + extrinsics.yml), Middlebury calib.txt, EuRoC sensor.yaml pairs.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <memory>
#include <string>

namespace heft {

class StereoCalibration {
public:
    static constexpr int kMaxImageSide_px = 16384;  // larger than any camera Heft will meet (a 50 Mpx one is 8688 wide)
    StereoCalibration() = default;
    // An ideal rectified pair (what the simulator renders).
    static StereoCalibration rectified(cv::Size size, double fx, double fy, double cx, double cy, double baseline_m);
    // A raw pair: intrinsics, distortion, and the pose of the right camera in the left's frame as
    // OpenCV writes it (X_right = R X_left + T). Throws heft::Error when it is not rectifiable.
    static StereoCalibration fromRaw(cv::Size size, const cv::Mat& M1, const cv::Mat& D1, const cv::Mat& M2,
                                     const cv::Mat& D2, const cv::Mat& R, const cv::Mat& T,
                                     const std::string& origin);
    // Detects the format from the file. sizeHint is used when the file does not state the size.
    static StereoCalibration load(const std::string& path, cv::Size sizeHint = {});

    // The calibration of the images rectify() produces: distortion-free, row-aligned, no remap.
    // A recording of rectified frames stores this one.
    StereoCalibration rectifiedGeometry() const;

    // Writes OpenCV's stereo YAML (M1 D1 M2 D2 R T plus the image size); load() reads it back.
    void save(const std::string& path) const;

    cv::Size imageSize() const { return size_; }
    double fx() const { return fx_; }
    double fy() const { return fy_; }
    double cxLeft() const { return cxLeft_; }
    double cxRight() const { return cxRight_; }
    double cy() const { return cy_; }
    double baseline_m() const { return baseline_; }
    bool needsRemap() const { return bool(maps_); }
    const std::string& origin() const { return origin_; }

    // Disparity as the matcher measures it (xl - xr) for a point at depth Z, and back.
    // (xl - cxL) - (xr - cxR) = f B / Z, so d = f B / Z - (cxR - cxL): Middlebury's doffs.
    double disparityAtDepth(double z_m) const { return fx_ * baseline_ / z_m - (cxRight_ - cxLeft_); }
    double depthAtDisparity(double disparity_px) const;  // <= 0 when not in front of the rig
    // 3D point in the left camera frame (metres; x right, y down, z forward). NaN when d_eff <= 0.
    Eigen::Vector3d triangulate(double xl, double yl, double xr) const;

    // Remaps raw images into the rectified geometry (no-op for an already rectified pair). The
    // maps are built at the first call, once the images are known to be the calibration's size
    // (a calibration declaring a huge image allocates nothing until such images arrive). Throws
    // heft::Error naming the calibration when the images differ from its size.
    void rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& leftOut, cv::Mat& rightOut) const;

private:
    cv::Size size_;
    double fx_ = 0, fy_ = 0, cxLeft_ = 0, cxRight_ = 0, cy_ = 0, baseline_ = 0;
    cv::Mat M1_, D1_, M2_, D2_, R_, T_;  // the raw model, kept for save()
    struct RemapMaps;                   // built once, on first use, shared by copies
    std::shared_ptr<RemapMaps> maps_;   // null for an already rectified pair
    cv::Mat R1_, R2_, P1_, P2_;         // the rectification the maps are built from
    std::string origin_;
};

}  // namespace heft
