#include "core/teach/snapshotter.h"

#include "core/error.h"

#include <algorithm>

namespace heft {

void SnapshotParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_SNAPSHOT_PARAMS(HEFT_PARAM_BIND)
}

void SnapshotParams::validate() const {
    if (interval_frames < 1) throw Error("snapshot.interval_frames must be at least 1");
    if (slack_frames < 0) throw Error("snapshot.slack_frames must not be negative");
    if (max_head_age_frames < 0) throw Error("snapshot.max_head_age_frames must not be negative");
    if (image_quality < 0 || image_quality > 100)
        throw Error("snapshot.image_quality must be 0 (keep no image) to 100, not " + std::to_string(image_quality));
}

Snapshotter::Snapshotter(SnapshotParams params, double armSpeed_mps, double frameInterval_s)
    : params_(params), armSpeedPerFrame_m_(armSpeed_mps * frameInterval_s) {
    params_.validate();
    if (!(frameInterval_s > 0)) throw Error("the snapshotter needs a positive frame interval");
}

bool Snapshotter::due(int64_t framesSinceStart) const {
    return framesSinceStart > 0 && framesSinceStart % params_.interval_frames == 0;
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
