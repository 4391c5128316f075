#pragma once
// A snapshot (paper 1, section 3.3): the head features of the trajectories that moved enough,
// taken every few frames, each with its label and the reasons for it, so that a stage's effect can
// be read off (and evaluated with that stage on or off) without running the session again.
#include "core/stereo_matcher.h"

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace heft {

enum class FeatureLabel : uint8_t { Arm = 0, Object = 1, Background = 2 };
const char* featureLabelName(FeatureLabel l);

struct SnapshotFeature {
    StereoFeature feature;
    int64_t trajectoryId = 0;
    FeatureLabel label = FeatureLabel::Object;  // under the session's parameters
    // Why: each stage's verdict.
    bool inWorkspace = true;
    float armRatio = NAN;         // nearest / second-nearest arm-database distance (NaN: no database)
    bool armMatch = false;        // armRatio below the ratio threshold (Lowe's test)
    bool armShape = false;        // where training saw the arm at this pose (arm.shape_radius_m)
    bool onArmTrajectory = false; // its trajectory's features mostly match the arm database
    int16_t trajectoryArmVotes = 0, trajectoryVotes = 0;  // its trajectory's arm matches / snapshots so far
    float pathDistance_m = NAN;   // eq. 3 to the nearest reference path (NaN: not compared)
    int16_t pathFrames = 0;       // frames in its trajectory's path window
    bool pathKept = true;         // within the motion filter's threshold (true when not compared)
    bool pathByGripper = false;   // compared with the reported gripper path, not the arm's trajectories
    bool refinedAway = false;     // marked arm by cross-object refinement
    bool operatorSet = false;     // `label` is the operator's (snapshot review): it wins over every stage
};

// The label a feature gets with the background motion filter on or off (refinement included).
FeatureLabel labelWith(const SnapshotFeature& f, bool motionFilter);
// Why the feature got its label, for an operator: "arm: matches the arm database (ratio 0.62)".
std::string labelReason(const SnapshotFeature& f);

struct Snapshot {
    int64_t id = 0;  // row in the object database (0: not stored)
    int number = 0;  // 0, 1, ... within its session
    int64_t frame = 0;
    double time_s = 0;
    cv::Size imageSize;  // of the left image the features were found in
    // The gripper's pose the arm reported at the snapshot's frame, in the left camera frame
    // (X_camera = T X_gripper): places the snapshot's features in the held object's own frame
    // (issue 22). Nothing when the arm reported no pose or the camera's pose is unknown.
    std::optional<Eigen::Isometry3d> cameraFromGripper;
    std::vector<SnapshotFeature> features;
    cv::Mat descriptors;  // row i: descriptor of features[i], CV_32F x 128
    std::vector<unsigned char> imageJpeg;  // the left image at the snapshot (empty: not kept)
    size_t count(FeatureLabel l) const;
};

}  // namespace heft
