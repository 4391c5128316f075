#include "core/error.h"
#include "core/teach/snapshotter.h"
#include "teach_fixtures.h"

#include <gtest/gtest.h>

using namespace heft;
using heft::test::descriptorAt;
using heft::test::featureSet;
using heft::test::randomDescriptor;

TEST(Snapshotter, EveryFifthFrame) {
    Snapshotter s({}, 0.1, 0.1);
    EXPECT_FALSE(s.due(0));
    EXPECT_FALSE(s.due(4));
    EXPECT_TRUE(s.due(5));
    EXPECT_TRUE(s.due(10));
}

TEST(Snapshotter, ThresholdIsArmSpeedPerFrameTimesFramesLessTheSlack) {
    // 0.1 m/s at 10 Hz: 1 cm per frame; 5 frames since the last snapshot, 2 of slack: 3 cm.
    Snapshotter s({}, 0.1, 0.1);
    EXPECT_NEAR(s.threshold_m(5), 0.03, 1e-12);
    EXPECT_NEAR(s.threshold_m(2), 0.0, 1e-12);
    EXPECT_NEAR(s.threshold_m(0), 0.0, 1e-12);  // never negative
    SnapshotParams one;
    one.slack_frames = 1;  // the rule's "- 1" read as one frame
    EXPECT_NEAR(Snapshotter(one, 0.1, 0.1).threshold_m(5), 0.04, 1e-12);
}

TEST(Snapshotter, OnlyTrajectoriesThatMovedEnoughAndAreFresh) {
    TrackerParams tp;
    tp.position_tolerance_m = 0;
    TrajectoryTracker tracker(tp, 0.1);
    Snapshotter snap({}, 0.1, 0.1);
    snap.begin(0);
    cv::Mat moving = randomDescriptor(1), slow = randomDescriptor(2), stale = randomDescriptor(3);
    for (int f = 0; f <= 5; ++f) {
        std::vector<heft::test::FeatureSpec> specs = {
            {{0.009 * f, 0, 1}, 0, descriptorAt(moving, 20, unsigned(10 + f))},  // 4.5 cm by frame 5
            {{0.5 + 0.005 * f, 0, 1}, 0, descriptorAt(slow, 20, unsigned(20 + f))}};  // 2.5 cm of the 3 needed
        if (f < 4) specs.push_back({{-0.5 + 0.009 * f, 0, 1}, 0, descriptorAt(stale, 20, unsigned(30 + f))});
        tracker.update(featureSet(specs), f, f * 0.1);
    }
    auto ids = snap.take(tracker, 5);
    ASSERT_EQ(ids.size(), 1u);
    EXPECT_NEAR(tracker.find(ids[0])->head.position_m.x(), 0.045, 1e-9);
    // The next snapshot measures from here: no motion since, nothing qualifies.
    EXPECT_TRUE(snap.take(tracker, 10).empty());
}

TEST(Snapshotter, BadParametersAreRefused) {
    SnapshotParams p;
    p.interval_frames = 0;
    EXPECT_THROW(Snapshotter(p, 0.1, 0.1), Error);
    EXPECT_THROW(Snapshotter({}, 0.1, 0.0), Error);
}

TEST(Snapshotter, WhileTheGripperTurnsEveryTurnInterval) {
    SnapshotParams p;  // interval 5, turn interval 3, turning: 1 degree since the last snapshot
    Snapshotter s(p, 0.1, 0.1);
    std::vector<int64_t> taken;
    // Frames 0-11 turn 1.2 degrees a frame, then the wrist holds still.
    double sinceLast_deg = 0;
    for (int64_t f = 0; f <= 30; ++f) {
        if (f > 0 && f <= 11) sinceLast_deg += 1.2;
        if (s.due(f, sinceLast_deg)) taken.push_back(f), sinceLast_deg = 0;
    }
    EXPECT_EQ(taken, (std::vector<int64_t>{3, 6, 9, 12, 17, 22, 27}));
}

TEST(Snapshotter, ATurnBelowTheThresholdKeepsThePapersInterval) {
    SnapshotParams p;
    p.turn_min_deg = 2.0;
    Snapshotter s(p, 0.1, 0.1);
    std::vector<int64_t> taken;
    for (int64_t f = 0; f <= 15; ++f)
        if (s.due(f, 1.5)) taken.push_back(f);  // 1.5 degrees since each snapshot: not a turn
    EXPECT_EQ(taken, (std::vector<int64_t>{5, 10, 15}));
    SnapshotParams bad;
    bad.turn_interval_frames = 0;
    EXPECT_THROW(Snapshotter(bad, 0.1, 0.1), Error);
}
