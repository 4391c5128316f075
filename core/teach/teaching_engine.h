#pragma once
// One teaching session over any stereo source (paper 1, sections 3.2-3.5): stereo features,
// trajectories, snapshots, arm separation and the background motion filter, frame by frame.
// An arm-training session labels every snapshot feature arm (the gripper is empty); an object
// session separates arm from object features with the arm database. Results are immutable and
// shared, so a GUI or a CLI can hold them while the engine goes on.
#include "core/calibration.h"
#include "core/frame.h"
#include "core/sift_features.h"
#include "core/stereo_matcher.h"
#include "core/teach/arm_database.h"
#include "core/teach/feature_region.h"
#include "core/teach/motion_filter.h"
#include "core/teach/snapshot.h"
#include "core/teach/snapshotter.h"
#include "core/teach/trajectory_tracker.h"

#include <Eigen/Geometry>

#include <deque>
#include "core/session_kind.h"

#include <memory>
#include <optional>
#include <vector>

namespace heft {


struct TeachParams {
    SiftParams sift;
    StereoParams stereo;
    TrackerParams tracker;
    SnapshotParams snapshot;
    MotionParams motion;
    RegionParams region;
};

struct SessionSetup {
    SessionKind kind = SessionKind::ObjectTeaching;
    StereoCalibration calibration;
    double frameRate_hz = 15;
    double commandedSpeed_mps = 0;                     // of the arm's motion; ArmSpeed unless tracker.arm_speed_mps
    std::optional<Eigen::AlignedBox3d> workspace;      // the gripper's workspace, world frame
    std::optional<Eigen::Isometry3d> worldFromCamera;  // pose of the left camera
    std::shared_ptr<const ArmDatabase> armDatabase;    // needed by object sessions
    // A resumed session numbers its snapshots on from the stopped one's, so that snapshot k is
    // still taken where the arm training's snapshot k was (the arm's shape check compares them).
    int firstSnapshotNumber = 0;
    // Each frame's arm state was paired with it at a measured camera-arm offset (a live rig, or a
    // recording of one): the feature region allows region.live_latency_s for it, not latency_s.
    bool pairedAtMeasuredOffset = false;
};

// A trajectory extended in this frame, as the live view draws it.
struct TrackView {
    int64_t id = 0;
    cv::Point2f pt;                  // left image
    Eigen::Vector3f head_m;          // left camera frame
    int64_t length = 0;              // features in the trajectory
    std::vector<cv::Point2f> trail;  // recent left-image positions, oldest first
    std::vector<Eigen::Vector3f> trail_m;  // the same positions in the left camera frame
};

struct StageTimings {
    double sift_ms = 0, match_ms = 0, track_ms = 0, snapshot_ms = 0, total_ms = 0;
};

struct FrameResult {
    int64_t frame = 0;
    double time_s = 0;
    int64_t sessionFrame = 0;  // 0-based count within the session
    size_t leftFeatures = 0, rightFeatures = 0, stereoFeatures = 0;
    TrackerUpdate tracker;
    size_t liveTrajectories = 0;
    std::vector<TrackView> tracks;
    std::shared_ptr<const Snapshot> snapshot;  // set on the frames that took one
    std::optional<StereoRegions> regions;      // where SIFT looked; nothing: the whole images
    StageTimings timings;
};

class TeachingEngine {
public:
    // Throws heft::Error on bad parameters or an object session without an arm database.
    TeachingEngine(const TeachParams& params, SessionSetup setup);
    std::shared_ptr<const FrameResult> process(const StereoFrame& frame);

    SessionKind kind() const { return setup_.kind; }
    double armSpeed_mps() const { return armSpeed_; }
    const std::vector<std::shared_ptr<const Snapshot>>& snapshots() const { return snapshots_; }
    const TrajectoryTracker& tracker() const { return tracker_; }
    int64_t framesProcessed() const { return sessionFrame_; }

private:
    std::shared_ptr<Snapshot> takeSnapshot(int64_t frame, double time_s);
    void label(Snapshot& s);
    std::vector<TrackView> trackViews() const;
    void rememberGripper(const StereoFrame& frame);
    std::optional<StereoRegions> regionsFor(const StereoFrame& frame) const;

    TeachParams params_;
    SessionSetup setup_;
    double armSpeed_;
    StereoFeatureExtractor stereo_;
    TrajectoryTracker tracker_;
    Snapshotter snapshotter_;
    MotionFilter motion_;
    std::deque<GripperSample> gripper_;  // camera frame
    std::optional<Eigen::Isometry3d> lastGripper_;  // this frame's reported gripper pose, camera frame
    // The arm's reported orientation at the last snapshot (or the session's start): how far the
    // held object has turned since, for the snapshot rule.
    std::optional<Eigen::Quaterniond> snapshotOrientation_;
    std::vector<std::shared_ptr<const Snapshot>> snapshots_;
    int64_t sessionFrame_ = 0;     // frames processed
    int64_t firstFrameIndex_ = 0;  // the camera's index of the session's first frame
};

}  // namespace heft
