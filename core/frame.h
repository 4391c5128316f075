#pragma once
// What an algorithm stage may see of one moment of a session: the two rectified images, when and
// which frame it is, and the arm's reported state. Ground truth is deliberately not here
// (see ground_truth.h).
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <optional>

namespace heft {

// The gripper pose as the arm reports it: in the world frame, metres.
struct ArmState {
    double time_s = 0.0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    bool moving = false;
};

// No arm's gripper is this far from its base: the longest industrial arms reach about 4 m, a
// large gantry some tens of metres. A state farther away is a unit error (millimetres sent as
// metres) or garbage, and every driver refuses it like one that is not finite.
constexpr double kArmMaxReach_m = 100;

// A camera's pose in the world from its extrinsics (X_camera = R_cw X_world + t_cw).
inline Eigen::Isometry3d worldFromCamera(const Eigen::Matrix3d& R_cw, const Eigen::Vector3d& t_cw) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = R_cw.transpose();
    pose.translation() = -R_cw.transpose() * t_cw;
    return pose;
}

struct StereoFrame {
    int64_t index = 0;
    double time_s = 0.0;
    cv::Mat left;   // CV_8UC3 or CV_8UC1, rectified
    cv::Mat right;  // same size and type as left
    std::optional<ArmState> arm;
};

}  // namespace heft
