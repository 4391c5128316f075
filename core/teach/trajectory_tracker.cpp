#include "core/teach/trajectory_tracker.h"

#include "core/error.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace heft {

void TrackerParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_TRACKER_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void TrackerParams::validate() const {
    const std::string prefix = "tracker.";
    HEFT_TRACKER_PARAMS(HEFT_PARAM_CHECK)
}

// Eq. 1 alone (position_tolerance_m = 0) asks a feature of the held object to land within exactly
// the distance the object moved: stereo triangulation noise (about 5 mm in depth at 0.9 m for
// half a pixel of disparity error with the Bumblebee2's 0.12 m baseline) then pushes half of the
// object's features outside it and breaks their trajectories. The tolerance is that noise.
TrajectoryTracker::TrajectoryTracker(TrackerParams params, double armSpeed_mps)
    : params_(params), armSpeed_(armSpeed_mps) {
    params_.validate();
    if (!(armSpeed_mps > 0)) throw Error("the tracker needs a positive ArmSpeed (tracker.arm_speed_mps)");
    // A trajectory is searched at most max_unseen_s after its last feature, so no search radius
    // exceeds this: the 27 cells around a feature hold every trajectory it could join.
    cell_m_ = std::max(1e-3, searchRadius_m(params_.max_unseen_s));
}

void TrajectoryTracker::cellCoords(const Eigen::Vector3f& p, int& x, int& y, int& z) const {
    x = int(std::floor(p.x() / cell_m_));
    y = int(std::floor(p.y() / cell_m_));
    z = int(std::floor(p.z() / cell_m_));
}

TrajectoryTracker::CellKey TrajectoryTracker::cellAt(int x, int y, int z) const {
    // 21 bits per axis: +-1 million cells, far beyond any depth a stereo rig measures.
    auto u = [](int v) { return (int64_t(v) + (1 << 20)) & ((int64_t(1) << 21) - 1); };
    return (u(x) << 42) | (u(y) << 21) | u(z);
}

TrajectoryTracker::CellKey TrajectoryTracker::cellOf(const Eigen::Vector3f& p) const {
    int x, y, z;
    cellCoords(p, x, y, z);
    return cellAt(x, y, z);
}

void TrajectoryTracker::link(int slot) {
    CellKey k = cellOf(slots_[slot].head.position_m.cast<float>());
    grid_[k].push_back(slot);
    slotCell_[slot] = k;
}

void TrajectoryTracker::unlink(int slot) {
    auto it = grid_.find(slotCell_[slot]);
    if (it == grid_.end()) return;
    auto& v = it->second;
    for (size_t i = 0; i < v.size(); ++i)
        if (v[i] == slot) {
            v[i] = v.back();
            v.pop_back();
            break;
        }
    if (v.empty()) grid_.erase(it);
}

int TrajectoryTracker::match(const StereoFeature& f, const float* descriptor, double time_s) const {
    Eigen::Vector3f p = f.position_m.cast<float>();
    int cx, cy, cz;
    cellCoords(p, cx, cy, cz);
    const float fvThresholdSq = float(params_.descriptor_threshold * params_.descriptor_threshold);
    float bestSq = std::numeric_limits<float>::infinity();
    int best = -1;
    for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) {
                auto it = grid_.find(cellAt(cx + dx, cy + dy, cz + dz));
                if (it == grid_.end()) continue;
                for (int slot : it->second) {
                    const Trajectory& t = slots_[slot];
                    // Cheapest tests first; the result is Algorithm 2's: all three gates, then
                    // the nearest descriptor.
                    double r = searchRadius_m(time_s - t.headTime_s);
                    if ((t.head.position_m.cast<float>() - p).squaredNorm() > float(r * r)) continue;
                    if (orientationDifference(f.left.angle, t.head.left.angle) > params_.orientation_threshold_deg)
                        continue;
                    float d = descriptorDistanceSq(descriptor, t.descriptor.data());
                    if (d <= fvThresholdSq && d < bestSq) bestSq = d, best = slot;
                }
            }
    return best;
}

int TrajectoryTracker::startTrajectory(const StereoFeature& f, const float* descriptor, int64_t frame,
                                       double time_s) {
    int slot;
    if (!free_.empty()) {
        slot = free_.back();
        free_.pop_back();
    } else {
        slot = int(slots_.size());
        slots_.emplace_back();
        slotCell_.push_back(0);
    }
    Trajectory& t = slots_[slot];
    t = Trajectory();
    t.id = nextId_++;
    t.snapshotPosition_m = f.position_m.cast<float>();
    slotOfId_[t.id] = slot;
    ++live_;
    extend(slot, f, descriptor, frame, time_s);
    return slot;
}

void TrajectoryTracker::extend(int slot, const StereoFeature& f, const float* descriptor, int64_t frame,
                               double time_s) {
    Trajectory& t = slots_[slot];
    if (t.length > 0) unlink(slot);
    t.head = f;
    std::memcpy(t.descriptor.data(), descriptor, sizeof(float) * kSiftDescriptorSize);
    t.headFrame = frame;
    t.headTime_s = time_s;
    t.path.push_back({frame, time_s, f.position_m.cast<float>()});
    while (int(t.path.size()) > params_.path_window) t.path.pop_front();
    ++t.length;
    link(slot);
}

size_t TrajectoryTracker::retire(double time_s) {
    size_t n = 0;
    for (int slot = 0; slot < int(slots_.size()); ++slot) {
        Trajectory& t = slots_[slot];
        if (!t.id || time_s - t.headTime_s <= params_.max_unseen_s) continue;
        unlink(slot);
        slotOfId_.erase(t.id);
        t = Trajectory();  // frees the path's memory
        free_.push_back(slot);
        --live_;
        ++n;
    }
    return n;
}

TrackerUpdate TrajectoryTracker::update(const StereoFeatureSet& set, int64_t frame, double time_s) {
    if (!set.features.empty() &&
        (set.descriptors.cols != kSiftDescriptorSize || set.descriptors.type() != CV_32F ||
         set.descriptors.rows != int(set.features.size())))
        throw Error("tracker: expected one 128-float SIFT descriptor per feature, got " +
                    std::to_string(set.descriptors.rows) + "x" + std::to_string(set.descriptors.cols));
    TrackerUpdate u;
    assignment_.assign(set.features.size(), -1);
    for (size_t i = 0; i < set.features.size(); ++i) {
        const StereoFeature& f = set.features[i];
        if (!f.position_m.allFinite()) continue;
        const float* d = set.descriptors.ptr<float>(int(i));
        int slot = match(f, d, time_s);
        if (slot >= 0) {
            extend(slot, f, d, frame, time_s);
            ++u.joined;
        } else {
            slot = startTrajectory(f, d, frame, time_s);
            ++u.started;
        }
        assignment_[i] = slots_[slot].id;
    }
    u.retired = retire(time_s);
    return u;
}

const Trajectory* TrajectoryTracker::find(int64_t id) const {
    auto it = slotOfId_.find(id);
    return it == slotOfId_.end() ? nullptr : &slots_[it->second];
}

Trajectory* TrajectoryTracker::find(int64_t id) {
    auto it = slotOfId_.find(id);
    return it == slotOfId_.end() ? nullptr : &slots_[it->second];
}

}  // namespace heft
