#include "hw/arm_drivers/arm_state_history.h"

#include <algorithm>

namespace heft::hw {

void ArmStateHistory::push(const ArmState& s) {
    if (!states_.empty() && s.time_s <= states_.back().time_s) return;
    states_.push_back(s);
    while (states_.size() > 2 && states_.front().time_s < s.time_s - window_) states_.pop_front();
}

std::optional<ArmState> ArmStateHistory::latest() const {
    if (states_.empty()) return std::nullopt;
    return states_.back();
}

std::optional<ArmState> ArmStateHistory::at(double t) const {
    constexpr double kEdge_s = 0.1;  // how far beyond the samples the end state still stands
    if (states_.empty()) return std::nullopt;
    if (t <= states_.front().time_s) {
        if (states_.front().time_s - t > kEdge_s) return std::nullopt;
        ArmState s = states_.front();
        s.time_s = t;
        return s;
    }
    if (t >= states_.back().time_s) {
        if (t - states_.back().time_s > kEdge_s) return std::nullopt;
        ArmState s = states_.back();
        s.time_s = t;
        return s;
    }
    auto hi = std::lower_bound(states_.begin(), states_.end(), t,
                               [](const ArmState& s, double v) { return s.time_s < v; });
    auto lo = hi - 1;
    double w = (t - lo->time_s) / (hi->time_s - lo->time_s);
    ArmState s;
    s.time_s = t;
    s.position_m = (1 - w) * lo->position_m + w * hi->position_m;
    s.orientation = lo->orientation.slerp(w, hi->orientation);
    s.moving = lo->moving || hi->moving;
    return s;
}

}  // namespace heft::hw
