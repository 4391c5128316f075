#pragma once
// The arm's recent poses, as reported and timestamped on arrival, so each camera frame gets the
// pose at its own time: interpolated (position linearly, orientation by slerp) at frame time minus
// the arm's latency. Bounded: poses older than the window are dropped.
#include "core/frame.h"

#include <deque>
#include <optional>

namespace heft::hw {

class ArmStateHistory {
public:
    explicit ArmStateHistory(double window_s = 5.0) : window_(window_s) {}
    void push(const ArmState& s);  // in time order; an older state than the newest is ignored
    // The pose at time t_s: interpolated between the two states around it, the nearest end state
    // within 0.1 s outside them, nothing otherwise.
    std::optional<ArmState> at(double t_s) const;
    std::optional<ArmState> latest() const;
    size_t size() const { return states_.size(); }

private:
    double window_;
    std::deque<ArmState> states_;
};

}  // namespace heft::hw
