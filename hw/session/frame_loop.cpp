#include "hw/session/frame_loop.h"

#include "core/error.h"
#include "hw/arm.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/sim/sim_rig.h"

namespace heft::hw {

FrameLoopResult runFrameLoop(StereoSource& source, const sim::SimRig* rig, Arm* arm, bool armMoves, const FrameLoopRules& rules,
                             const FrameLoopHooks& hooks) {
    auto stopArm = [&] {
        if (arm && arm->busy()) arm->stop();
    };
    FrameLoopResult r;
    for (;;) {
        if (rules.maxFrames > 0 && r.frames >= rules.maxFrames) return r.end = FrameLoopEnd::FrameLimit, r;
        if (hooks.beforeFrame) hooks.beforeFrame();
        if (hooks.stopRequested && hooks.stopRequested()) {
            stopArm();
            return r.end = FrameLoopEnd::Stopped, r;
        }
        // The session lasts while the arm moves (checked after the first frame: it is under way).
        if (rules.untilArmStops && r.frames > 0 && ((rig && !rig->arm().busy()) || (armMoves && arm && !arm->busy())))
            return r.end = FrameLoopEnd::MotionDone, r;
        std::optional<StereoFrame> frame;
        try {
            frame = source.next();
        } catch (const std::exception&) {
            stopArm();  // the cameras failed: the arm does not go on alone
            throw;
        }
        if (!frame) return r.end = FrameLoopEnd::SourceEnded, r;
        if (arm) {
            if (!arm->connected()) {
                stopArm();
                throw Error(arm->name() + ": " + arm->fault() + "; the session stops here");
            }
            frame->arm = arm->stateAt(source.captureClock_s().value_or(NetworkArm::now()));
        }
        try {
            if (hooks.onFrame) hooks.onFrame(*frame);
        } catch (const std::exception&) {
            stopArm();
            throw;
        }
        ++r.frames;
    }
}

}  // namespace heft::hw
