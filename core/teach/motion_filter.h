#pragma once
// Background motion filter (paper 1, section 3.5). Features outside the workspace volume are
// dropped; every other trajectory's 3D path is compared with the arm's trajectories by the
// normalised path distance (eq. 2: positions relative to the last matching frame; eq. 3: the mean
// distance over the matching frames) and kept only when it is within the threshold of some arm
// trajectory. The paper's future work is the option `motion.reference=kinematics`: compare with
// the gripper path the arm reports instead, searching over the arm's unknown latency.
#include "core/frame.h"
#include "core/params.h"
#include "core/teach/trajectory.h"

#include <Eigen/Geometry>

#include <deque>
#include <limits>
#include <optional>
#include <vector>

namespace heft {

#define HEFT_MOTION_PARAMS(X)                                                                                       \
    X(bool, enabled, true, noLimit(), "", "Compare trajectory paths with the arm's and drop those that differ (paper Table 2)") \
    X(std::string, reference, "arm-features", oneOf("arm-features|kinematics"), "",                                                                  \
      "arm-features: the arm's trajectories (paper); kinematics: the gripper path the arm reports")                \
    X(double, path_threshold_m, 0.0096, inRange(0, 10), "m", "Max eq. 3 distance to an arm path (paper: 0.21 + 3 x 0.25 cm) [bound: larger than any workspace]")      \
    X(int, min_common_frames, 3, inRange(2, 10000), "frames", "Paths are compared over at least this many matching frames [bound: as tracker.path_window]")           \
    X(int, full_common_frames, 6, inRange(2, 10000), "frames",                                                                        \
      "A trajectory this long must share this many frames with its reference (a short overlap hides a turn) [bound: as tracker.path_window]")    \
    X(int, min_arm_support, 2, inRange(0, 100000), "count",                                                                            \
      "An arm trajectory is a reference only when this many other arm trajectories move like it [bound: more trajectories than a frame holds]")                \
    X(bool, workspace_filter, true, noLimit(), "", "Drop features outside the workspace volume")                              \
    X(double, workspace_margin_m, 0.15, inRange(0, 10), "m", "Workspace volume: the gripper's workspace grown by this on every side [bound: larger than any workspace]") \
    X(double, kinematics_max_lag_s, 0.3, inRange(0, 10), "s", "kinematics: latency of the reported gripper pose searched up to this [bound: with the smallest step, 10,000 latencies searched]") \
    X(double, kinematics_lag_step_s, 0.01, inRange(0.001, 1), "s", "kinematics: step of the latency search [bound: a finer step makes the search a billion latencies long]")                          \
    X(double, kinematics_threshold_m, 0.015, inRange(0, 10), "m", "kinematics: max eq. 3 distance to the gripper path [bound: larger than any workspace]") \
    X(bool, kinematics_fallback, true, noLimit(), "",                                                                \
      "arm-features: while no arm trajectory is in view, trajectories are compared with the reported gripper path, at path_threshold_m (false: the paper's rule: everything is kept then)")

struct MotionParams {
    HEFT_MOTION_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "motion.");
    void validate() const;
    bool kinematics() const { return reference == "kinematics"; }
};

// The gripper poses the arm reported, in the left camera frame, with their times.
struct GripperSample {
    double time_s;
    Eigen::Vector3d position_m;
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// Eq. 2-3: mean distance between two paths normalised to their last common frame, over their
// common frames. Nothing when they share fewer than minCommon frames.
// When the gripper turns (issue 22), two points of one rigid body no longer move by the same
// displacement: with `turns` (the reported gripper poses), the offset of a from b at each common
// frame k is compared with the offset at the last common frame m turned by the gripper's rotation
// since, |(a_k - b_k) - R_k R_m^T (a_m - b_m)|; without a turn this is eq. 2 exactly, so a point
// fixed on the turning gripper stays within the threshold and one that only translates does not.
std::optional<double> normalisedPathDistance(const std::deque<PathPoint>& a, const std::deque<PathPoint>& b,
                                             int minCommon, const std::deque<GripperSample>* turns = nullptr);

// Eq. 3 against the reported gripper path, shifted by the latency (searched in [0, maxLag]) that
// fits best: the reported pose at time t + lag is where the gripper was at t. Nothing when fewer
// than minCommon trajectory points fall inside the reported span. The gripper's reported
// rotation is taken into account as in normalisedPathDistance.
std::optional<double> kinematicPathDistance(const std::deque<PathPoint>& path, const std::deque<GripperSample>& gripper,
                                            int minCommon, double maxLag_s, double lagStep_s);

class MotionFilter {
public:
    // workspace: in the world frame; worldFromCamera: the left camera's pose. Without either, the
    // workspace test passes everything.
    MotionFilter(MotionParams params, std::optional<Eigen::AlignedBox3d> workspace,
                 std::optional<Eigen::Isometry3d> worldFromCamera);
    bool inWorkspace(const Eigen::Vector3d& cameraPoint_m) const;
    // Distance of a trajectory's path to the nearest reference: the arm trajectories, or the
    // gripper path. Nothing when no reference shares enough frames with it.
    std::optional<double> distanceToArm(const Trajectory& t, const std::vector<const Trajectory*>& armTrajectories,
                                        const std::deque<GripperSample>& gripper) const;
    // The arm trajectories that are fit to be references: those that this many others move like.
    // One chance arm-database match on a moving background object must not make it "the arm".
    // With `gripper` (the reported poses), a turning gripper's trajectories are compared as one rigid body.
    std::vector<const Trajectory*> consistentArm(const std::vector<const Trajectory*>& armTrajectories,
                                                 const std::deque<GripperSample>& gripper = {}) const;
    // The filter's verdict on one trajectory. Compared with a reference (the arm's trajectories, or
    // the reported gripper path: with motion.reference=kinematics, or while no arm trajectory is
    // in view and kinematics_fallback is on): kept within its threshold. Not compared (distance
    // NaN): a trajectory no reference shares enough frames with cannot be shown to move with the
    // arm and is dropped, unless there is no reference at all, when nothing can judge it and it
    // is kept.
    struct Verdict {
        double distance_m = std::numeric_limits<double>::quiet_NaN();
        bool kept = true;
        bool byGripperPath = false;
    };
    Verdict judge(const Trajectory& t, const std::vector<const Trajectory*>& armTrajectories,
                  const std::deque<GripperSample>& gripper) const;
    double threshold_m() const { return params_.kinematics() ? params_.kinematics_threshold_m : params_.path_threshold_m; }
    const MotionParams& params() const { return params_; }
    const std::optional<Eigen::Isometry3d>& worldFromCamera() const { return worldFromCamera_; }

private:
    MotionParams params_;
    std::optional<Eigen::AlignedBox3d> workspace_;
    std::optional<Eigen::Isometry3d> worldFromCamera_;
};

}  // namespace heft
