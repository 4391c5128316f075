#pragma once
// The hand-eye file: OpenCV FileStorage YAML holding base_from_camera (4x4, metres: a point in
// the rectified left camera's frame into the arm's base frame), gripper_from_board, the residuals
// per pose, when it was made, and which camera and arm. A session refuses a file made for
// another camera (its rectified geometry differs from the session's calibration).
#include "core/calib/hand_eye.h"
#include "core/calibration.h"

#include <Eigen/Geometry>

#include <string>

namespace heft {

struct HandEyeFile {
    Eigen::Isometry3d baseFromCamera = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d gripperFromBoard = Eigen::Isometry3d::Identity();
    std::string method, created, arm, camera;  // created: ISO 8601 UTC; arm and camera as named at calibration
    // The rectified camera it was made with: image size, focal length, principal points, baseline.
    cv::Size imageSize;
    double fx = 0, fy = 0, cxLeft = 0, cxRight = 0, cy = 0, baseline_m = 0;
    int posesUsed = 0, posesSkipped = 0;
    double residual_mm = 0, residual_deg = 0;
    std::vector<PoseResidual> poses;
    std::string path;  // where it was loaded from
};

HandEyeFile handEyeFileFor(const HandEyeResult& result, const StereoCalibration& calib, const std::string& arm,
                           const std::string& camera);
// Written whole or not at all. Throws heft::Error naming the path.
void saveHandEye(const HandEyeFile& file, const std::string& path);
// Throws heft::Error naming the path and the field that is missing or wrong.
HandEyeFile loadHandEye(const std::string& path);
// Empty when `calib` is the camera the file was made for; otherwise what differs, naming both.
std::string handEyeCameraMismatch(const HandEyeFile& file, const StereoCalibration& calib);

}  // namespace heft
