// The one frame loop (hw/session/frame_loop.h) of record, sim-record and the window's preview:
// a session lasts while its arm moves, a frame carries the arm's state, and a camera that fails
// stops a moving arm before the error goes on.
#include "core/error.h"
#include "hw/arm.h"
#include "hw/session/frame_loop.h"
#include "hw/settings.h"
#include "hw/sim/sim_rig.h"

#include <gtest/gtest.h>

namespace heft::hw {
namespace {

class CountingSource : public StereoSource {
public:
    explicit CountingSource(int frames, bool failAtEnd = false) : left_(frames), failAtEnd_(failAtEnd) {}
    std::string description() const override { return "counting"; }
    const StereoCalibration& calibration() const override { return calib_; }
    double frameRate_hz() const override { return 10; }
    std::optional<StereoFrame> next() override {
        if (left_-- <= 0) {
            if (failAtEnd_) throw Error("the camera went away");
            return std::nullopt;
        }
        StereoFrame f;
        f.index = index_++;
        return f;
    }

private:
    StereoCalibration calib_;
    int left_;
    bool failAtEnd_;
    int64_t index_ = 0;
};

// An arm that moves for `moving` looks at busy(), then stands.
class StubArm : public Arm {
public:
    explicit StubArm(int moving) : moving_(moving) {}
    std::string name() const override { return "stub arm"; }
    ArmState state() const override { return ArmState{}; }
    const ArmLimits& limits() const override { return limits_; }
    void execute(const MotionCommand&) override {}
    void stop() override { stopped = true, moving_ = 0; }
    bool busy() const override { return moving_-- > 0; }
    bool stopped = false;

private:
    ArmLimits limits_;
    mutable int moving_;
};

TEST(FrameLoop, ASessionLastsWhileItsArmMovesAndEachFrameCarriesTheArmsState) {
    CountingSource source(100);
    StubArm arm(5);
    int withState = 0;
    FrameLoopHooks hooks;
    hooks.onFrame = [&](StereoFrame& f) { withState += f.arm.has_value(); };
    FrameLoopResult r = runFrameLoop(source, nullptr, &arm, true, {}, hooks);
    EXPECT_EQ(r.end, FrameLoopEnd::MotionDone);
    EXPECT_EQ(r.frames, 6);  // the first frame, then one per look while it moved
    EXPECT_EQ(withState, 6);
}

TEST(FrameLoop, EndsAtItsFrameLimitAtAStopAndAtTheSourcesEnd) {
    CountingSource many(100);
    EXPECT_EQ(runFrameLoop(many, nullptr, nullptr, false, {7, false}, {}).frames, 7);
    int polled = 0;
    FrameLoopHooks stop;
    stop.stopRequested = [&] { return ++polled > 3; };
    FrameLoopResult stopped = runFrameLoop(many, nullptr, nullptr, false, {}, stop);
    EXPECT_EQ(stopped.end, FrameLoopEnd::Stopped);
    EXPECT_EQ(stopped.frames, 3);
    CountingSource few(4);
    FrameLoopResult ended = runFrameLoop(few, nullptr, nullptr, false, {}, {});
    EXPECT_EQ(ended.end, FrameLoopEnd::SourceEnded);
    EXPECT_EQ(ended.frames, 4);
}

TEST(FrameLoop, AFailingCameraStopsTheMovingArmFirst) {
    CountingSource failing(3, true);
    StubArm arm(1000);
    EXPECT_THROW(runFrameLoop(failing, nullptr, &arm, true, {}, {}), Error);
    EXPECT_TRUE(arm.stopped);
}

TEST(FrameLoop, TheSimulatedRigsSessionEndsWithItsMotion) {
    Settings settings;
    settings.sim.arm_speed_mps = 0.25;  // the arm's fastest: a short square
    auto rig = sim::makeSimRig(settings.sim);
    rig->arm().execute(rig->defaultMotion());
    FrameLoopResult r = runFrameLoop(*rig, rig.get(), nullptr, false, {}, {});
    EXPECT_EQ(r.end, FrameLoopEnd::MotionDone);
    EXPECT_GT(r.frames, 2);
    EXPECT_LT(r.frames, 200);
}

}  // namespace
}  // namespace heft::hw
