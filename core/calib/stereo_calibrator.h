#pragma once
// Stereo calibration from chessboard views (OpenCV): corners with sub-pixel refinement, each
// camera's intrinsics, the stereo extrinsics, rectification. The file it writes is the format of
// OpenCV's stereo calibration sample (M1 D1 M2 D2 R T, plus R1 R2 P1 P2 Q), which
// StereoCalibration::load reads; ROS camera_info YAML per camera on request.
#include <opencv2/core.hpp>

#include <string>
#include <utility>
#include <vector>

namespace heft {

struct ChessboardSpec {
    cv::Size innerCorners{9, 6};  // inner corners per row and column
    double square_m = 0.025;
    // A stereo reprojection error above this is refused, not written: the images are not of one
    // rig, left and right are mixed up, or corners were misdetected (a good rig gives < 0.5 px).
    double maxRms_px = 2.0;
};

// Left/right image paths from an OpenCV image list (XML/YAML "imagelist": left, right, left, ...;
// paths relative to the list) or a folder of left*/right* images paired by name.
std::vector<std::pair<std::string, std::string>> stereoImagePairs(const std::string& listOrFolder);

struct CameraIntrinsics {
    cv::Mat K, D;  // 3x3, 1x5 (CV_64F)
    double rms = 0;
};

struct StereoCalibrationResult {
    cv::Size imageSize;
    int pairsFound = 0, pairsUsed = 0;
    std::vector<std::string> rejected;  // "left07.jpg: no chessboard"
    std::vector<double> perViewError_px;  // per used pair, stereo
    CameraIntrinsics left, right;
    cv::Mat R, T, E, F;                   // X_right = R X_left + T
    cv::Mat R1, R2, P1, P2, Q;
    double rms = 0;                       // stereo reprojection error, px
    double baseline_m() const { return cv::norm(T); }
};

// One chessboard view seen by both cameras: the sub-pixel corners in each image.
struct ChessboardView {
    std::string name;
    std::vector<cv::Point2f> left, right;
};

// The board's inner corners in a grey image, sub-pixel refined; false when the whole board is not seen.
bool detectChessboard(const cv::Mat& grey, const ChessboardSpec& board, std::vector<cv::Point2f>& corners);

// The calibration of views collected one by one (the camera panel's dialog does that live).
// Throws heft::Error with fewer than 3 views.
StereoCalibrationResult calibrateStereoViews(const std::vector<ChessboardView>& views, cv::Size imageSize,
                                             const ChessboardSpec& board);

// Throws heft::Error (naming the file) for an unreadable image or images of different sizes, and
// when fewer than 3 pairs show the whole board in both images.
StereoCalibrationResult calibrateStereo(const std::vector<std::pair<std::string, std::string>>& pairs,
                                        const ChessboardSpec& board);

void saveStereoCalibration(const StereoCalibrationResult& r, const std::string& path);
// ROS camera_info YAML (image_width, camera_matrix, distortion_model plumb_bob, rectification_matrix,
// projection_matrix) for the left (0) or right (1) camera.
void saveRosCameraInfo(const StereoCalibrationResult& r, int camera, const std::string& name, const std::string& path);

}  // namespace heft
