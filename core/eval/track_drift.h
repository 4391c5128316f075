#pragma once
// Paper 1, Figure 4: how far the descriptor and the orientation of a held object's feature drift
// from those of the same physical point k frames earlier (k = 1 .. max gap). The paper measured it
// on its own camera and set the tracker's thresholds to mean + 3 sd "after 3 frames"; this measures
// it on any simulated recording, with the truth pairing the features: the held object only
// translates with the gripper, so a point of it keeps its offset from the gripper in every frame.
#include "core/ground_truth.h"
#include "core/stereo_matcher.h"

#include <Eigen/Core>

#include <deque>
#include <vector>

namespace heft::eval {

class TrackDrift {
public:
    // tolerance_m: two features are the same point when their offsets from the gripper agree
    // within this (a pixel is 1.4 mm at 0.7 m).
    explicit TrackDrift(int maxGapFrames, double tolerance_m = 0.003);

    // One frame in order: its stereo features, the truth, and the gripper in the left camera frame.
    void addFrame(const StereoFeatureSet& set, const GroundTruth& truth, const std::vector<Surface>& surfaces,
                  const StereoCalibration& calib, const Eigen::Vector3d& gripper_c);

    int maxGap() const { return int(descriptor_.size()); }
    // Samples at gap k are at index k - 1.
    const std::vector<std::vector<float>>& descriptorDistances() const { return descriptor_; }
    const std::vector<std::vector<float>>& orientationDifferences() const { return orientation_; }
    size_t heldFeatures() const { return held_; }

private:
    struct Point {
        Eigen::Vector3f offset_m;
        float size = 0, angle = 0;
        std::vector<float> descriptor;
    };
    double tolerance_m_;
    std::deque<std::vector<Point>> history_;  // the last frames, newest first
    std::vector<std::vector<float>> descriptor_, orientation_;
    size_t held_ = 0;
};

}  // namespace heft::eval
