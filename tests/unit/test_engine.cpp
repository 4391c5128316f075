#include "core/error.h"
#include "core/teach/engine_runner.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

using namespace heft;

namespace {

SessionSetup setup() {
    SessionSetup s;
    s.kind = SessionKind::ArmTraining;
    s.calibration = StereoCalibration::rectified({160, 120}, 100, 100, 79.5, 59.5, 0.12);
    s.frameRate_hz = 10;
    s.commandedSpeed_mps = 0.1;
    return s;
}

StereoFrame frame(int i) {
    StereoFrame f;
    f.index = i;
    f.time_s = i * 0.1;
    f.left = cv::Mat(120, 160, CV_8UC1);
    cv::randu(f.left, 0, 255);
    f.right = f.left.clone();
    return f;
}

template <class Pred>
bool eventually(Pred p, double seconds = 10) {
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (p()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return p();
}

}  // namespace

TEST(Engine, AnObjectSessionNeedsAnArmDatabase) {
    SessionSetup s = setup();
    s.kind = SessionKind::ObjectTeaching;
    EXPECT_THROW(TeachingEngine({}, s), Error);
    s.commandedSpeed_mps = 0;
    s.kind = SessionKind::ArmTraining;
    EXPECT_THROW(TeachingEngine({}, s), Error);  // no ArmSpeed at all
}

TEST(Engine, SnapshotsEveryFifthFrameInOrder) {
    TeachingEngine engine({}, setup());
    std::vector<int64_t> frames;
    int snapshots = 0;
    {
        EngineRunner runner(engine, 2, [&](std::shared_ptr<const FrameResult> r) {
            frames.push_back(r->frame);
            snapshots += r->snapshot != nullptr;
        });
        for (int i = 0; i < 11; ++i) ASSERT_TRUE(runner.push(frame(i)));
        runner.finish();
        runner.wait();
    }
    ASSERT_EQ(frames.size(), 11u);
    for (int i = 0; i < 11; ++i) EXPECT_EQ(frames[size_t(i)], i);
    EXPECT_EQ(snapshots, 2);  // frames 5 and 10
    EXPECT_EQ(engine.snapshots().size(), 2u);
}

TEST(Engine, PauseResumeAndCancel) {
    TeachingEngine engine({}, setup());
    std::atomic<int> seen{0};
    EngineRunner runner(engine, 100, [&](std::shared_ptr<const FrameResult>) { ++seen; });
    runner.pause();
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(runner.push(frame(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(seen.load(), 0);  // paused before the first frame
    runner.resume();
    EXPECT_TRUE(eventually([&] { return seen.load() >= 3; }));
    runner.cancel();
    runner.wait();
    int after = seen.load();
    EXPECT_LT(after, 20);  // the queued rest was dropped
    EXPECT_FALSE(runner.push(frame(99)));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(seen.load(), after);
}

TEST(Engine, AnEngineErrorReachesTheCaller) {
    TeachingEngine engine({}, setup());
    EngineRunner runner(engine, 2, {});
    StereoFrame bad = frame(0);
    bad.left = cv::Mat();  // SIFT refuses an empty image
    runner.push(bad);
    runner.finish();
    EXPECT_THROW(runner.wait(), Error);
}

// A live source never waits: with the engine held, frames beyond the queue's capacity drop the
// oldest unprocessed ones, counted; the newest are processed, in order.
TEST(Engine, ALiveSourceDropsTheOldestUnprocessedFrame) {
    TeachingEngine engine({}, setup());
    std::vector<int64_t> frames;
    std::mutex m;
    EngineRunner runner(engine, 2, [&](std::shared_ptr<const FrameResult> r) {
        std::lock_guard lock(m);
        frames.push_back(r->frame);
    });
    runner.pause();
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(runner.pushDroppingOldest(frame(i)));
    EXPECT_EQ(runner.dropped(), 8);
    runner.resume();
    runner.finish();
    runner.wait();
    EXPECT_EQ(frames, (std::vector<int64_t>{8, 9}));
}
