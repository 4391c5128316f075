#include "core/error.h"
#include "hw/motions.h"
#include "hw/sim/sim_arm.h"

#include <Eigen/Geometry>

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

TEST(Arm, TurningMotionsTurnTheWristThroughEverySideAndBack) {
    // The turn: the square in eight segments, 45 degrees of wrist each; the all-aspect motion adds
    // a second square tilting to +70 and -70 degrees.
    MotionCommand turn = teachingMotion("turn", {0, 0, 0.3}, 0.5, 0.1);
    ASSERT_EQ(turn.waypoints_m.size(), 9u);
    ASSERT_EQ(turn.orientations.size(), 9u);
    EXPECT_TRUE(checkMotion(turn, limits()).empty()) << checkMotion(turn, limits());
    sim::SimArm arm(limits(), turn.waypoints_m.front(), 0, 0, 1);
    arm.execute(turn);
    arm.advanceTo(2.5 + 1.25);  // half way along the second segment: 45 + 22.5 degrees
    Eigen::AngleAxisd yaw(arm.trueOrientation());
    EXPECT_NEAR(yaw.angle() * 180 / M_PI, 67.5, 1e-6);
    EXPECT_NEAR(std::abs(yaw.axis().z()), 1.0, 1e-9);
    EXPECT_NEAR(Eigen::AngleAxisd(arm.state().orientation).angle() * 180 / M_PI, 67.5, 1e-6);  // reported as well
    MotionCommand all = teachingMotion("all-aspect", {0, 0, 0.3}, 0.5, 0.1);
    EXPECT_EQ(all.waypoints_m.size(), 17u);
    EXPECT_TRUE(checkMotion(all, limits()).empty()) << checkMotion(all, limits());
    double most = 0;
    for (const auto& q : all.orientations) most = std::max(most, Eigen::AngleAxisd(q).angle() * 180 / M_PI);
    EXPECT_NEAR(most, 180.0, 1e-6);  // half the turn; the tilts reach 70
    EXPECT_THROW(teachingMotion("spin", {0, 0, 0.3}, 0.5, 0.1), heft::Error);
    EXPECT_THROW(teachingMotion("turn", {0, 0, 0.3}, 0.5, 0.1, {40.0, 70.0}), heft::Error);  // 40 does not divide 90
}

TEST(Arm, ATurnOutsideTheWristLimitsIsRefusedBeforeMoving) {
    sim::SimArm arm(limits(), {-0.25, 0, 0.05}, 0, 0, 1);
    // Tilted beyond 75 degrees: the object would slide out.
    MotionCommand tilted = teachingMotion("all-aspect", {0, 0, 0.3}, 0.5, 0.1, {45.0, 75.0});
    tilted.orientations[12] = Eigen::Quaterniond(Eigen::AngleAxisd(80 * M_PI / 180, Eigen::Vector3d::UnitX()));
    EXPECT_NE(checkMotion(tilted, arm.limits()).find("tilts the gripper 80.0 deg"), std::string::npos);
    EXPECT_THROW(arm.execute(tilted), heft::Error);
    // Turning faster than 45 deg/s: a 90 degree step on a 0.125 m segment at 0.1 m/s (72 deg/s).
    MotionCommand fast = teachingMotion("turn", {0, 0, 0.3}, 0.5, 0.1, {22.5, 70.0});
    for (size_t i = 0; i < fast.orientations.size(); ++i)
        fast.orientations[i] = Eigen::Quaterniond(Eigen::AngleAxisd(double(i) * M_PI / 2, Eigen::Vector3d::UnitZ()));
    EXPECT_NE(checkMotion(fast, arm.limits()).find("faster than the arm's limit"), std::string::npos);
    EXPECT_THROW(arm.execute(fast), heft::Error);
    MotionCommand mismatched = teachingMotion("turn", {0, 0, 0.3}, 0.5, 0.1);
    mismatched.orientations.pop_back();
    EXPECT_THROW(arm.execute(mismatched), heft::Error);
    // Nothing moved.
    EXPECT_FALSE(arm.busy());
    arm.advanceTo(3.0);
    EXPECT_NEAR((arm.truePosition() - Eigen::Vector3d(-0.25, 0, 0.05)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(arm.trueOrientation()).angle(), 0.0, 1e-12);
}
