#pragma once
// The one loop that takes frames from a source for as long as a session lasts and hands each to
// its caller: `heft record` and `heft sim-record` write them to a recording, the window previews
// (and, asked to, records) them. A session lasts while its arm moves (the simulated rig's, or a
// real arm running its motion), until a frame limit, a stop, or the end of the source; each frame
// of a real arm's session carries the arm's state at the frame's capture time. A failing camera
// stops the arm before the error goes on: the arm never moves on alone.
#include "hw/stereo_source.h"

#include <cstdint>
#include <functional>

namespace heft::hw {

class Arm;
namespace sim { class SimRig; }

struct FrameLoopRules {
    int64_t maxFrames = 0;      // 0: no limit
    bool untilArmStops = true;  // the session ends with the rig's (or the driven arm's) motion
};

struct FrameLoopHooks {
    std::function<bool()> stopRequested;      // polled before each frame
    std::function<void()> beforeFrame;        // before each frame is taken (the window: wait while paused)
    std::function<void(StereoFrame&)> onFrame;  // each frame, with its arm state
};

enum class FrameLoopEnd { FrameLimit, MotionDone, Stopped, SourceEnded };

struct FrameLoopResult {
    int64_t frames = 0;
    FrameLoopEnd end = FrameLoopEnd::SourceEnded;
};

// rig: the source's simulated rig (null otherwise); arm: a real arm beside the source (null: none),
// `armMoves` when it runs the session's motion. Throws what the source or onFrame throws (the arm
// stopped first), heft::Error when the arm loses its connection.
FrameLoopResult runFrameLoop(StereoSource& source, const sim::SimRig* rig, Arm* arm, bool armMoves, const FrameLoopRules& rules,
                             const FrameLoopHooks& hooks);

}  // namespace heft::hw
