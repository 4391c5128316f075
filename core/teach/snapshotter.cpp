#include "core/teach/snapshotter.h"

#include "core/error.h"

#include <algorithm>

namespace heft {

void SnapshotParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_SNAPSHOT_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void SnapshotParams::validate() const {
    const std::string prefix = "snapshot.";
    HEFT_SNAPSHOT_PARAMS(HEFT_PARAM_CHECK)
}

Snapshotter::Snapshotter(SnapshotParams params, double armSpeed_mps, double frameInterval_s)
    : params_(params), armSpeedPerFrame_m_(armSpeed_mps * frameInterval_s) {
    params_.validate();
    if (!(frameInterval_s > 0)) throw Error("the snapshotter needs a positive frame interval");
}

bool Snapshotter::due(int64_t framesSinceStart, double turnedSinceLastSnapshot_deg) {
    const int interval = turnedSinceLastSnapshot_deg >= params_.turn_min_deg ? params_.turn_interval_frames
                                                                             : params_.interval_frames;
    if (framesSinceStart <= 0 || framesSinceStart - lastDueFrame_ < interval) return false;
    // On the interval's grid, not at the frame that came: after a dropped frame the next snapshot
    // is not pushed later, so the session takes the snapshots it planned. Without drops the two
    // are the same frame.
    lastDueFrame_ += interval * ((framesSinceStart - lastDueFrame_) / interval);
    return true;
}

double Snapshotter::threshold_m(double framesSinceLast) const {
    return armSpeedPerFrame_m_ * std::max(0.0, framesSinceLast - params_.slack_frames);
}

std::vector<int64_t> Snapshotter::take(TrajectoryTracker& tracker, int64_t frame) {
    if (firstFrame_ < 0) firstFrame_ = frame;
    // The first snapshot measures motion since the session started.
    int64_t since = frame - (lastSnapshotFrame_ >= 0 ? lastSnapshotFrame_ : firstFrame_);
    double need = threshold_m(double(since));
    std::vector<int64_t> ids;
    tracker.forEachMutable([&](Trajectory& t) {
        if (frame - t.headFrame <= params_.max_head_age_frames) {
            float moved = (t.head.position_m.cast<float>() - t.snapshotPosition_m).norm();
            if (moved >= need) ids.push_back(t.id);
        }
        t.snapshotPosition_m = t.head.position_m.cast<float>();
    });
    std::sort(ids.begin(), ids.end());
    lastSnapshotFrame_ = frame;
    return ids;
}

}  // namespace heft
