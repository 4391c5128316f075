#pragma once
// Where features can matter during teaching (issue 21): the held object, the fingers and the palm
// are near the gripper, whose pose the arm reports with every frame. A box around that position,
// projected into each rectified image, is the region SIFT needs to see; the rest of the frame can
// only give background features, which the workspace filter labels background anyway. Detecting
// there alone is what brings teaching to the camera's frame rate on two cores. `region.mode=image`
// is the paper's whole-image detection.
#include "core/calibration.h"
#include "core/params.h"
#include "core/stereo_matcher.h"

#include <Eigen/Geometry>

#include <optional>

namespace heft {

#define HEFT_REGION_PARAMS(X)                                                                                      \
    X(std::string, mode, "gripper", oneOf("gripper|image"), "",                                                    \
      "gripper: detect SIFT only in the projection of a box around the reported gripper position (teaching); "    \
      "image: the whole image (paper). Frames without an arm pose, and recognition, use the whole image")         \
    X(double, reach_m, 0.15, aboveUpTo(0, 10), "m",                                                                        \
      "Half size of the box: the held object, fingers, palm and marker lie within this of the gripper's "         \
      "reported position along each axis (default scene: a 12 cm can's bottom 0.09 m below, the palm's top 0.1 m above) [bound: larger than any workspace]") \
    X(double, latency_s, 0.3, inRange(0, 10), "s",                                                                     \
      "The box also grows by the arm's speed times this: the reported pose may be this old (as motion.kinematics_max_lag_s) [bound: an arm later than this is not connected]") \
    X(double, live_latency_s, 0.05, inRange(0, 10), "s",                                                               \
      "In place of latency_s when the source pairs each frame with the arm's state at a measured camera-arm offset (a live session, its recording): what the pairing leaves, the camera's jitter and the estimate's error, stays under this") \
    X(int, margin_px, 24, inRange(0, 16384), "px",                                                                        \
      "Pixels added around each projected box: SIFT's scale space and the descriptor window of a feature near "   \
      "the box's edge reach beyond it (a 4-sigma window of a 6 px feature is ~ 35 px across) [bound: the widest image]")

struct RegionParams {
    HEFT_REGION_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "region.");
    void validate() const;
    bool gripper() const { return mode == "gripper"; }
};

// The smallest rectangles that hold the projections of every corner of `box_camera` (the left
// camera's frame, metres), grown by marginPx and clipped to the image. Nothing when a corner is
// not in front of both cameras (the projection of such a box is not bounded by its corners'):
// the caller then uses the whole images.
std::optional<StereoRegions> projectBox(const StereoCalibration& calibration, const Eigen::AlignedBox3d& box_camera,
                                        int marginPx);

// The box around a gripper position (world frame) and its projection: what the teaching engine
// detects in for a frame whose arm pose is known. armSpeed_mps grows the box by speed x latency
// (params.latency_s, or params.live_latency_s for frames paired at a measured offset).
std::optional<StereoRegions> gripperRegions(const RegionParams& params, const StereoCalibration& calibration,
                                            const Eigen::Isometry3d& worldFromCamera,
                                            const Eigen::Vector3d& gripper_world, double armSpeed_mps,
                                            bool pairedAtMeasuredOffset = false);

}  // namespace heft
