#pragma once
// Algorithm 2 of Sushkov & Sammut (2011): each new stereo feature joins the trajectory whose head
// is within ArmSpeed x (CurTime - DetectTime) in 3D (eq. 1), within the orientation threshold and
// within the descriptor threshold, choosing the nearest descriptor among those; otherwise it
// starts a new trajectory. Features of one frame are inserted in order, so a trajectory extended
// in this frame has DetectTime = CurTime and takes no second feature of the frame (as in the
// paper's sequential insertion). A uniform 3D grid whose cell is the largest possible search
// radius makes each insertion look at 27 cells, not at every trajectory.
//
// The thresholds: the paper set mean + 3 sd of its Figure 4 drift (100 +- 50, 1.3 +- 1.2 deg after
// 3 frames: 250 and 5 deg). `heft track-thresholds` measures the same drift on the simulated rig
// and finds the paper's figures (98 +- 56, 1.25 +- 1.5 deg), but the tails are heavier than a
// Gaussian's: the paper's gates pass 87% of true one-frame links, so a feature survives the four
// links before a snapshot 57% of the time. The defaults pass 95% (81% over four links; the 95th
// percentiles one frame apart are 275 and 9.1 deg), still far below unrelated features (540 +- 58),
// and only within the 3D gate.
#include "core/params.h"
#include "core/teach/trajectory.h"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace heft {

#define HEFT_TRACKER_PARAMS(X)                                                                                   \
    X(double, arm_speed_mps, 0.0, inRange(0, 10), "m/s",                                                                        \
      "ArmSpeed of eq. 1 and of the snapshot rule: the fastest the held object moves (0: the arm's commanded speed) [bound: faster than any arm]") \
    X(double, position_tolerance_m, 0.01, inRange(0, 10), "m",                                                                  \
      "Added to eq. 1's radius: the stereo triangulation noise of a feature (paper: 0) [bound: larger than any workspace]")      \
    X(double, orientation_threshold_deg, 10.0, inRange(0, 180), "deg",                                                          \
      "oriThreshold: above 95% of one-frame drift on the held object (heft track-thresholds: 9.1; paper: 5)")   \
    X(double, descriptor_threshold, 300.0, inRange(0, 1024), "SIFT units",                                                        \
      "ftrVecThreshold: above 95% of one-frame drift on the held object (heft track-thresholds: 275; paper: 250) [bound: SIFT descriptors of norm 512 lie at most 725 apart]") \
    X(double, max_unseen_s, 1.0, aboveUpTo(0, 3600), "s", "A trajectory not extended for this long is retired (bounds memory) [bound: an hour of trajectories kept is the memory limit]")    \
    X(int, path_window, 45, inRange(2, 10000), "frames", "3D positions kept per trajectory for the path comparison [bound: positions kept per trajectory, memory]")

struct TrackerParams {
    HEFT_TRACKER_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "tracker.");
    void validate() const;  // throws heft::Error
};

struct TrackerUpdate {
    size_t joined = 0, started = 0, retired = 0;
};

class TrajectoryTracker {
public:
    // armSpeed_mps: the resolved ArmSpeed (params.arm_speed_mps, or the commanded speed).
    TrajectoryTracker(TrackerParams params, double armSpeed_mps);

    // Inserts the features of one frame (features[i] has descriptor row i) taken at time_s, then
    // retires trajectories unseen for longer than max_unseen_s.
    TrackerUpdate update(const StereoFeatureSet& features, int64_t frame, double time_s);

    size_t size() const { return live_; }
    // Visits every live trajectory.
    template <class F>
    void forEach(F&& f) const {
        for (const auto& t : slots_)
            if (t.id) f(t);
    }
    template <class F>
    void forEachMutable(F&& f) {
        for (auto& t : slots_)
            if (t.id) f(t);
    }
    const Trajectory* find(int64_t id) const;
    Trajectory* find(int64_t id);
    // Ids of the trajectories extended in the last update, in feature order (-1 for none).
    const std::vector<int64_t>& lastAssignment() const { return assignment_; }
    double searchRadius_m(double dt_s) const { return armSpeed_ * dt_s + params_.position_tolerance_m; }
    const TrackerParams& params() const { return params_; }
    double armSpeed_mps() const { return armSpeed_; }

private:
    using CellKey = int64_t;
    CellKey cellOf(const Eigen::Vector3f& p) const;
    CellKey cellAt(int x, int y, int z) const;
    void cellCoords(const Eigen::Vector3f& p, int& x, int& y, int& z) const;
    void link(int slot);
    void unlink(int slot);
    int match(const StereoFeature& f, const float* descriptor, double time_s) const;
    int startTrajectory(const StereoFeature& f, const float* descriptor, int64_t frame, double time_s);
    void extend(int slot, const StereoFeature& f, const float* descriptor, int64_t frame, double time_s);
    size_t retire(double time_s);

    TrackerParams params_;
    double armSpeed_;
    double cell_m_;
    std::vector<Trajectory> slots_;  // id 0: free slot
    std::vector<int> free_;
    std::unordered_map<CellKey, std::vector<int>> grid_;
    std::vector<CellKey> slotCell_;
    std::vector<int64_t> assignment_;
    std::unordered_map<int64_t, int> slotOfId_;
    int64_t nextId_ = 1;
    size_t live_ = 0;
};

}  // namespace heft
