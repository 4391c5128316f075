#include "core/teach/motion_filter.h"

#include "core/error.h"

#include <algorithm>
#include <limits>

namespace heft {

void MotionParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_MOTION_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void MotionParams::validate() const {
    const std::string prefix = "motion.";
    HEFT_MOTION_PARAMS(HEFT_PARAM_CHECK)
    if (full_common_frames < min_common_frames)
        throw Error("motion.full_common_frames must be at least motion.min_common_frames");
}

namespace {

// Eq. 2-3 over matched positions (first path, second path), in frame order: both relative to their
// last matched position, then the mean distance between them.
double meanNormalisedDistance(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& common) {
    const Eigen::Vector3d pm = common.back().first, qm = common.back().second;
    double sum = 0;
    for (const auto& [p, q] : common) sum += ((p - pm) - (q - qm)).norm();
    return sum / double(common.size());
}

// The same for a turning body: the offsets p - q compared with the last one turned by the
// rotation R_k R_m^T of each frame (rotations[k], one per common frame).
double meanRigidDistance(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& common,
                         const std::vector<Eigen::Quaterniond>& rotations) {
    const Eigen::Vector3d dm = common.back().first - common.back().second;
    const Eigen::Quaterniond Rm = rotations.back().conjugate();
    double sum = 0;
    for (size_t k = 0; k < common.size(); ++k)
        sum += ((common[k].first - common[k].second) - (rotations[k] * Rm) * dm).norm();
    return sum / double(common.size());
}

struct GripperPose {
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
};

// The reported gripper pose at time t, interpolated; nothing outside the samples.
std::optional<GripperPose> gripperAt(const std::deque<GripperSample>& g, double t) {
    if (g.empty() || t < g.front().time_s || t > g.back().time_s) return std::nullopt;
    auto it = std::lower_bound(g.begin(), g.end(), t, [](const GripperSample& s, double v) { return s.time_s < v; });
    if (it == g.begin()) return GripperPose{it->position_m, it->orientation};
    auto prev = it - 1;
    double span = it->time_s - prev->time_s;
    double w = span > 0 ? (t - prev->time_s) / span : 0.0;
    return GripperPose{prev->position_m + w * (it->position_m - prev->position_m), prev->orientation.slerp(w, it->orientation)};
}

// Whether the gripper turned while these samples were reported (the paper's motions never do).
bool turned(const std::deque<GripperSample>& g) {
    constexpr double kNoTurn_rad = 1e-6;
    for (const auto& s : g)
        if (s.orientation.angularDistance(g.front().orientation) > kNoTurn_rad) return true;
    return false;
}

}  // namespace

std::optional<double> normalisedPathDistance(const std::deque<PathPoint>& a, const std::deque<PathPoint>& b,
                                             int minCommon, const std::deque<GripperSample>* turns) {
    // Both paths are in frame order: walk them together, collecting the common frames.
    thread_local std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> common;
    thread_local std::vector<double> times;
    common.clear(), times.clear();
    size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        if (a[i].frame < b[j].frame) ++i;
        else if (b[j].frame < a[i].frame) ++j;
        else times.push_back(a[i].time_s), common.emplace_back(a[i++].position_m.cast<double>(), b[j++].position_m.cast<double>());
    }
    if (int(common.size()) < minCommon) return std::nullopt;
    if (!turns || !turned(*turns)) return meanNormalisedDistance(common);
    thread_local std::vector<Eigen::Quaterniond> rotations;
    rotations.clear();
    for (double t : times) {
        // Outside the reported span the nearest report stands in.
        double at = std::clamp(t, turns->front().time_s, turns->back().time_s);
        rotations.push_back(gripperAt(*turns, at)->orientation);
    }
    return meanRigidDistance(common, rotations);
}

std::optional<double> kinematicPathDistance(const std::deque<PathPoint>& path, const std::deque<GripperSample>& gripper,
                                            int minCommon, double maxLag, double step) {
    std::optional<double> best;
    const bool turning = turned(gripper);
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> common;
    std::vector<Eigen::Quaterniond> rotations;
    for (double lag = 0; lag <= maxLag + 1e-9; lag += step) {
        common.clear(), rotations.clear();
        for (const auto& p : path)
            if (auto g = gripperAt(gripper, p.time_s + lag)) {
                common.emplace_back(p.position_m.cast<double>(), g->position);
                rotations.push_back(g->orientation);
            }
        if (int(common.size()) < minCommon) continue;
        double d = turning ? meanRigidDistance(common, rotations) : meanNormalisedDistance(common);
        if (!best || d < *best) best = d;
    }
    return best;
}

MotionFilter::MotionFilter(MotionParams params, std::optional<Eigen::AlignedBox3d> workspace,
                           std::optional<Eigen::Isometry3d> worldFromCamera)
    : params_(std::move(params)), workspace_(workspace), worldFromCamera_(worldFromCamera) {
    params_.validate();
    if (workspace_) {
        Eigen::Vector3d m = Eigen::Vector3d::Constant(params_.workspace_margin_m);
        workspace_ = Eigen::AlignedBox3d(workspace_->min() - m, workspace_->max() + m);
    }
}

bool MotionFilter::inWorkspace(const Eigen::Vector3d& p) const {
    if (!params_.workspace_filter || !workspace_ || !worldFromCamera_) return true;
    return workspace_->contains(*worldFromCamera_ * p);
}

std::vector<const Trajectory*> MotionFilter::consistentArm(const std::vector<const Trajectory*>& arm,
                                                           const std::deque<GripperSample>& gripper) const {
    if (params_.min_arm_support <= 0) return arm;
    // Two points of the turning gripper move alike only once its rotation is taken into account.
    const std::deque<GripperSample>* turns = turned(gripper) ? &gripper : nullptr;
    std::vector<int> support(arm.size(), 0);
    for (size_t i = 0; i < arm.size(); ++i)
        for (size_t j = i + 1; j < arm.size(); ++j) {
            auto d = normalisedPathDistance(arm[i]->path, arm[j]->path, params_.min_common_frames, turns);
            if (d && *d <= params_.path_threshold_m) ++support[i], ++support[j];
        }
    std::vector<const Trajectory*> out;
    for (size_t i = 0; i < arm.size(); ++i)
        if (support[i] >= params_.min_arm_support) out.push_back(arm[i]);
    return out;
}

std::optional<double> MotionFilter::distanceToArm(const Trajectory& t, const std::vector<const Trajectory*>& arm,
                                                  const std::deque<GripperSample>& gripper) const {
    if (params_.kinematics())
        return kinematicPathDistance(t.path, gripper, params_.min_common_frames, params_.kinematics_max_lag_s,
                                     params_.kinematics_lag_step_s);
    // Over a few frames a circling object and a straight-moving arm look alike; a trajectory
    // with a longer path is compared over more of it.
    int need = std::clamp(int(t.path.size()), params_.min_common_frames,
                          std::max(params_.min_common_frames, params_.full_common_frames));
    std::optional<double> best;
    const std::deque<GripperSample>* turns = turned(gripper) ? &gripper : nullptr;  // once, not per reference
    for (const Trajectory* a : arm) {
        if (a->id == t.id) continue;
        auto d = normalisedPathDistance(t.path, a->path, need, turns);
        if (d && (!best || *d < *best)) best = d;
    }
    return best;
}

MotionFilter::Verdict MotionFilter::judge(const Trajectory& t, const std::vector<const Trajectory*>& arm,
                                         const std::deque<GripperSample>& gripper) const {
    const bool kinematics = params_.kinematics();
    if (auto d = distanceToArm(t, arm, gripper)) return {*d, *d <= threshold_m(), kinematics};
    // The arm out of view (behind the object, outside the image) leaves no path to compare with;
    // the arm still reports where its gripper is. The same eq. 3 distance, so the paper's threshold.
    // While any arm trajectory is in view the paper's rule stands.
    const bool fallback = !kinematics && params_.kinematics_fallback && arm.empty() && !gripper.empty();
    if (fallback)
        if (auto d = kinematicPathDistance(t.path, gripper, params_.min_common_frames, params_.kinematics_max_lag_s,
                                           params_.kinematics_lag_step_s))
            return {*d, *d <= params_.path_threshold_m, true};
    const bool haveReference = kinematics || fallback ? !gripper.empty() : !arm.empty();
    Verdict notCompared;
    notCompared.kept = !haveReference;
    return notCompared;
}

}  // namespace heft
