#include "core/error.h"
#include "hw/sim/sim_arm.h"

#include <gtest/gtest.h>

using namespace heft::hw;

namespace {
ArmLimits limits() {
    ArmLimits l;
    l.workspace_m = Eigen::AlignedBox3d(Eigen::Vector3d(-0.5, -0.5, 0), Eigen::Vector3d(0.5, 0.5, 0.8));
    l.maxSpeed_mps = 0.25;
    return l;
}
}  // namespace

TEST(Arm, CommandsOutsideTheLimitsAreRefusedWhole) {
    sim::SimArm arm(limits(), {0, 0, 0.3}, 0, 0, 1);
    MotionCommand tooFast = squarePath({0, 0, 0.3}, 0.5, 0.3);
    EXPECT_NE(checkMotion(tooFast, arm.limits()).find("exceeds"), std::string::npos);
    EXPECT_THROW(arm.execute(tooFast), heft::Error);
    MotionCommand outside = squarePath({0, 0, 0.3}, 1.2, 0.1);
    EXPECT_NE(checkMotion(outside, arm.limits()).find("outside the workspace"), std::string::npos);
    EXPECT_THROW(arm.execute(outside), heft::Error);
    EXPECT_FALSE(arm.busy());
    MotionCommand empty;
    EXPECT_FALSE(checkMotion(empty, arm.limits()).empty());
}

TEST(Arm, FollowsTheSquareAtTheCommandedSpeed) {
    sim::SimArm arm(limits(), {-0.25, 0, 0.05}, 0, 0, 1);
    arm.execute(squarePath({0, 0, 0.3}, 0.5, 0.1));
    ASSERT_TRUE(arm.busy());
    arm.advanceTo(2.5);  // 0.25 m along the bottom side
    EXPECT_NEAR(arm.truePosition().x(), 0.0, 1e-9);
    EXPECT_NEAR(arm.truePosition().z(), 0.05, 1e-9);
    arm.advanceTo(7.5);  // 0.75 m: half way up the right side
    EXPECT_NEAR(arm.truePosition().x(), 0.25, 1e-9);
    EXPECT_NEAR(arm.truePosition().z(), 0.30, 1e-9);
    arm.advanceTo(25);  // past the end: back at the start, idle
    EXPECT_FALSE(arm.busy());
    EXPECT_NEAR((arm.truePosition() - Eigen::Vector3d(-0.25, 0, 0.05)).norm(), 0, 1e-9);
}

TEST(Arm, ReportedPoseLagsAndStopHolds) {
    sim::SimArm arm(limits(), {-0.25, 0, 0.05}, 0.2, 0, 1);
    arm.execute(squarePath({0, 0, 0.3}, 0.5, 0.1));
    for (double t = 0; t <= 1.0 + 1e-9; t += 1.0 / 15) arm.advanceTo(t);
    // True x at t = 1 s is -0.15; reported is where it was 0.2 s earlier, 2 cm behind.
    EXPECT_NEAR(arm.truePosition().x(), -0.15, 1e-6);
    EXPECT_NEAR(arm.state().position_m.x(), -0.17, 2e-3);
    arm.stop();
    Eigen::Vector3d held = arm.truePosition();
    arm.advanceTo(3.0);
    EXPECT_FALSE(arm.busy());
    EXPECT_NEAR((arm.truePosition() - held).norm(), 0, 1e-12);
}
