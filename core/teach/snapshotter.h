#pragma once
// The snapshot rule of paper 1, section 3.3: every N frames, the latest features of the
// trajectories that moved at least ArmSpeed x (TimeSinceLastSnapshot - 1) since the previous
// snapshot.
//
// The unit of time: frames, with ArmSpeed in metres per frame. In seconds, "- 1" would be longer
// than the whole 5-frame interval at any frame rate above 5 Hz, the threshold would be negative
// and every static background feature would be snapshotted. In frames, the slack is how many of
// the interval's frames of motion a trajectory may miss. The default is two: with one, a feature
// first seen a frame late sits exactly at the threshold (half of them fall below it by stereo
// noise), and where the square path turns within the interval the gripper's displacement over five
// frames is 3.5 frames of motion, so a snapshot there lost most of the object. Static background
// still moves by nothing (3 frames of motion are 6.7 cm at the teaching rate).
#include "core/params.h"
#include "core/teach/trajectory_tracker.h"

#include <vector>

namespace heft {

#define HEFT_SNAPSHOT_PARAMS(X)                                                                  \
    X(int, interval_frames, 5, inRange(1, 100000), "frames", "A snapshot every this many frames (paper: 5) [bound: longer than any session]")         \
    X(int, turn_interval_frames, 3, inRange(1, 100000), "frames",                                                   \
      "While the gripper turns the object (snapshot.turn_min_deg since the last snapshot) a snapshot every this many " \
      "frames instead: a turning face's trajectories end before the paper's 5 frames (docs/results.md, aspects) [bound: longer than any session]") \
    X(double, turn_min_deg, 1.0, aboveUpTo(0, 360), "deg",                                                           \
      "The gripper turned at least this much since the last snapshot: the object is turning (a square never turns) [bound: a whole turn]") \
    X(double, slack_frames, 2.0, inRange(0, 100000), "frames", "The '- 1' of the rule: frames of motion not required [bound: longer than any session]") \
    X(int, max_head_age_frames, 0, inRange(0, 100000), "frames", "Only trajectories seen this recently take part (0: this frame) [bound: longer than any session]") \
    X(int, image_quality, 85, inRange(0, 100), "1", "JPEG quality of the left image kept with each snapshot, for review (0: keep none)")

struct SnapshotParams {
    HEFT_SNAPSHOT_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "snapshot.");
    void validate() const;
};

class Snapshotter {
public:
    // frameInterval_s: time between frames (1 / frame rate) to turn ArmSpeed into metres per frame.
    Snapshotter(SnapshotParams params, double armSpeed_mps, double frameInterval_s);
    // Called once per processed frame, with the camera frames since the session's first (0-based:
    // frames dropped at the camera's rate are counted, so they do not thin the snapshots): true
    // when it is a snapshot frame, interval_frames after the last one's place on the grid, or
    // turn_interval_frames after it when the gripper turned at least turn_min_deg since then. A
    // motion that never turns snapshots every interval_frames from the start, as the paper does.
    bool due(int64_t framesSinceStart, double turnedSinceLastSnapshot_deg = 0);
    // The session's first frame: the first snapshot measures motion since then.
    void begin(int64_t firstFrame) { firstFrame_ = firstFrame, lastSnapshotFrame_ = -1, lastDueFrame_ = 0; }
    // The minimum displacement for a snapshot taken `framesSinceLast` frames after the previous one.
    double threshold_m(double framesSinceLast) const;
    // The ids of the trajectories that take part in the snapshot at `frame`; then marks every live
    // trajectory's current position as its position at this snapshot.
    std::vector<int64_t> take(TrajectoryTracker& tracker, int64_t frame);
    const SnapshotParams& params() const { return params_; }

private:
    SnapshotParams params_;
    double armSpeedPerFrame_m_;
    int64_t lastSnapshotFrame_ = -1;
    int64_t firstFrame_ = -1;
    int64_t lastDueFrame_ = 0;  // counted like due()'s frames
};

}  // namespace heft
