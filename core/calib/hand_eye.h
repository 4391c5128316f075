#pragma once
// Hand-eye calibration of a fixed stereo camera and a moving arm holding a chessboard (paper 1's
// set-up): the left camera's pose in the arm's base frame and the board's in the gripper's, from
// the board seen at several gripper poses. OpenCV solves it (cv::calibrateHandEye on the
// eye-to-hand problem, cv::calibrateRobotWorldHandEye); every method it offers is tried and the
// one whose poses agree best with the measurements is kept.
#include "core/calib/stereo_calibrator.h"
#include "core/calibration.h"

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace heft {

struct HandEyeLimits {
    double maxResidual_mm = 5.0;   // median over the poses: above, the calibration is refused
    double maxResidual_deg = 1.0;
    double maxRightError_px = 2.0;  // the board's left-camera pose must reproject into the right image this well
    int minPoses = 5;               // poses with the board seen, needed to solve
};

// One gripper pose with what the rectified pair saw of the board.
struct HandEyeSample {
    std::string name;                   // "pose 3" or the recording's frame
    Eigen::Isometry3d baseFromGripper;  // as the arm reports it
    cv::Mat left, right;                // rectified images
};

// The board's pose in the rectified left camera from its corners (solvePnP), and how far the
// right camera sees them from where that pose puts them (px, RMS).
struct BoardPose {
    Eigen::Isometry3d cameraFromBoard;
    double rightError_px = 0;
};
// Nothing, with `why` set, when the board is not seen whole in both images.
std::optional<BoardPose> measureBoard(const cv::Mat& left, const cv::Mat& right, const StereoCalibration& calib,
                                      const ChessboardSpec& board, std::string& why);

// Empty when the gripper's rotations can determine the problem; otherwise why not (only
// translations, or turns all about one axis), before anything moves.
std::string degeneratePoses(const std::vector<Eigen::Isometry3d>& baseFromGripper);

struct PoseResidual {
    std::string name;
    bool used = false;
    std::string skipped;  // why not used
    double position_mm = 0, rotation_deg = 0, rightError_px = 0;
};

struct HandEyeMethodScore {
    std::string method;
    double residual_mm = 0, residual_deg = 0;  // medians
};

struct HandEyeResult {
    Eigen::Isometry3d baseFromCamera = Eigen::Isometry3d::Identity();  // a left-camera point into the base frame
    Eigen::Isometry3d gripperFromBoard = Eigen::Isometry3d::Identity();
    std::string method;
    std::vector<HandEyeMethodScore> methods;
    std::vector<PoseResidual> poses;  // every sample, in order
    int posesUsed = 0, posesSkipped = 0;
    double residual_mm = 0, residual_deg = 0;  // medians of the kept method
    std::string refused;                       // empty when within the limits
};

// Measures the board in every sample and solves. Throws heft::Error when too few poses show the
// board or their rotations are degenerate; a result over the limits comes back with `refused` set.
HandEyeResult solveHandEye(const std::vector<HandEyeSample>& samples, const StereoCalibration& calib,
                           const ChessboardSpec& board, const HandEyeLimits& limits);

// Angle between two rotations, degrees; distance between two translations, millimetres.
double rotationError_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translationError_mm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace heft
