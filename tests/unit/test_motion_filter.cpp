#include "core/error.h"
#include "core/db/row_codec.h"
#include "core/teach/motion_filter.h"
#include "core/teach/snapshot.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace heft;

namespace {

std::deque<PathPoint> line(int firstFrame, int frames, Eigen::Vector3f start, Eigen::Vector3f step, double fps = 10) {
    std::deque<PathPoint> p;
    for (int i = 0; i < frames; ++i)
        p.push_back({firstFrame + i, (firstFrame + i) / fps, start + float(i) * step});
    return p;
}

Trajectory trajectory(int64_t id, std::deque<PathPoint> path) {
    Trajectory t;
    t.id = id;
    t.path = std::move(path);
    return t;
}

}  // namespace

TEST(MotionFilter, PathsAreComparedRelativeToTheirLastCommonFrame) {
    // Same motion, 30 cm apart: eq. 2 removes the offset.
    auto a = line(0, 10, {0, 0, 1}, {0.01f, 0, 0});
    auto b = line(0, 10, {0.3f, 0.2f, 1.1f}, {0.01f, 0, 0});
    EXPECT_NEAR(*normalisedPathDistance(a, b, 3), 0.0, 1e-6);
}

TEST(MotionFilter, OnlyMatchingFramesCount) {
    auto a = line(0, 10, {0, 0, 1}, {0.01f, 0, 0});
    auto b = line(7, 10, {0, 0, 1}, {0.01f, 0, 0});  // shares frames 7, 8, 9
    EXPECT_NEAR(*normalisedPathDistance(a, b, 3), 0.0, 1e-6);
    EXPECT_FALSE(normalisedPathDistance(a, b, 4));
}

TEST(MotionFilter, APathAt0_9cmIsKeptAndOneAt1_1cmDropped) {
    // Two frames: the normalised positions differ only at the first, so eq. 3 is half the offset
    // there: a 1.8 cm (2.2 cm) drift gives 0.9 cm (1.1 cm).
    MotionParams p;
    p.min_common_frames = 2;
    MotionFilter filter(p, std::nullopt, std::nullopt);
    Trajectory arm = trajectory(1, line(0, 2, {0, 0, 1}, {0.02f, 0, 0}));
    for (auto [drift, kept] : {std::pair{0.018f, true}, std::pair{0.022f, false}}) {
        Trajectory t = trajectory(2, line(0, 2, {0.5f, 0, 1}, {0.02f + drift, 0, 0}));
        auto d = filter.distanceToArm(t, {&arm}, {});
        ASSERT_TRUE(d);
        EXPECT_NEAR(*d, drift / 2, 1e-6);
        EXPECT_EQ(*d <= filter.threshold_m(), kept) << drift;
    }
}

TEST(MotionFilter, TheNearestArmTrajectoryDecides) {
    MotionFilter filter({}, std::nullopt, std::nullopt);
    Trajectory up = trajectory(1, line(0, 10, {0, 0, 1}, {0, -0.01f, 0}));
    Trajectory right = trajectory(2, line(0, 10, {0, 0, 1}, {0.01f, 0, 0}));
    Trajectory t = trajectory(3, line(0, 10, {0.2f, 0.1f, 1}, {0.01f, 0, 0}));
    EXPECT_NEAR(*filter.distanceToArm(t, {&up, &right}, {}), 0.0, 1e-6);
    EXPECT_GT(*filter.distanceToArm(t, {&up}, {}), 0.02);
}

TEST(MotionFilter, KinematicsWithLatencyAreMatched) {
    // The gripper turns a corner at t = 1 s; the arm reports where it was 0.2 s earlier.
    auto truePos = [](double t) {
        return t < 1.0 ? Eigen::Vector3d(0.1 * t, 0, 1) : Eigen::Vector3d(0.1, 0.1 * (t - 1.0), 1);
    };
    std::deque<GripperSample> g;
    for (int i = 0; i < 40; ++i) g.push_back({i / 10.0, truePos(i / 10.0 - 0.2)});
    std::deque<PathPoint> path;
    for (int f = 5; f < 15; ++f)
        path.push_back({f, f / 10.0, (truePos(f / 10.0) + Eigen::Vector3d(0.3, 0, 0)).cast<float>()});
    EXPECT_NEAR(*kinematicPathDistance(path, g, 3, 0.3, 0.01), 0.0, 1e-5);
    EXPECT_GT(*kinematicPathDistance(path, g, 3, 0.0, 0.01), 0.005);  // latency ignored
    std::deque<PathPoint> other;
    for (int f = 5; f < 15; ++f) other.push_back({f, f / 10.0, Eigen::Vector3f(0.3f, 0.01f * f, 1)});
    EXPECT_GT(*kinematicPathDistance(other, g, 3, 0.3, 0.01), 0.01);
}

TEST(MotionFilter, FeaturesOutsideTheWorkspaceAreDropped) {
    MotionParams p;
    p.workspace_margin_m = 0.1;
    Eigen::Isometry3d worldFromCamera = Eigen::Isometry3d::Identity();
    worldFromCamera.translation() = Eigen::Vector3d(0, 0, -1);  // camera 1 m behind the origin
    MotionFilter filter(p, Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, -0.2, -0.2), Eigen::Vector3d(0.2, 0.2, 0.2)),
                        worldFromCamera);
    EXPECT_TRUE(filter.inWorkspace({0, 0, 1}));
    EXPECT_TRUE(filter.inWorkspace({0.29, 0, 1}));
    EXPECT_FALSE(filter.inWorkspace({0.31, 0, 1}));
    EXPECT_FALSE(filter.inWorkspace({0, 0, 2}));
    p.workspace_filter = false;
    MotionFilter off(p, Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), worldFromCamera);
    EXPECT_TRUE(off.inWorkspace({0, 0, 5}));
}

TEST(MotionFilter, BadParametersAreRefused) {
    MotionParams p;
    p.reference = "telepathy";
    EXPECT_THROW(MotionFilter(p, std::nullopt, std::nullopt), Error);
    p = {};
    p.min_common_frames = 1;
    EXPECT_THROW(MotionFilter(p, std::nullopt, std::nullopt), Error);
}

TEST(MotionFilter, ALoneArmTrajectoryIsNoReference) {
    // Three trajectories on the gripper move together; one "arm" trajectory on a moving
    // background object (a chance arm-database match) moves alone.
    Trajectory g1 = trajectory(1, line(0, 8, {0, 0, 1}, {0.01f, 0, 0}));
    Trajectory g2 = trajectory(2, line(0, 8, {0.05f, 0, 1}, {0.01f, 0, 0}));
    Trajectory g3 = trajectory(3, line(0, 8, {0.1f, 0, 1}, {0.01f, 0, 0}));
    Trajectory lone = trajectory(4, line(0, 8, {0.3f, 0, 1}, {0, 0.01f, 0}));
    MotionFilter filter({}, std::nullopt, std::nullopt);
    auto refs = filter.consistentArm({&g1, &g2, &g3, &lone});
    ASSERT_EQ(refs.size(), 3u);
    for (auto* r : refs) EXPECT_NE(r->id, 4);
}

TEST(MotionFilter, ALongTrajectoryIsComparedOverMoreThanItsLastFrames) {
    // The arm reference exists only for the last 3 frames; the candidate moved like it there but
    // went another way before. With a 10-frame path it must share 6 frames: no verdict from 3.
    MotionFilter filter({}, std::nullopt, std::nullopt);
    Trajectory arm = trajectory(1, line(7, 3, {0, 0, 1}, {0.01f, 0, 0}));
    std::deque<PathPoint> path = line(0, 7, {0.3f, -0.07f, 1}, {0, 0.01f, 0});
    for (auto& p : line(7, 3, {0.3f, 0, 1}, {0.01f, 0, 0})) path.push_back(p);
    Trajectory t = trajectory(2, path);
    EXPECT_FALSE(filter.distanceToArm(t, {&arm}, {}));
    MotionParams lenient;
    lenient.full_common_frames = 3;
    MotionFilter last3(lenient, std::nullopt, std::nullopt);
    EXPECT_NEAR(*last3.distanceToArm(t, {&arm}, {}), 0.0, 1e-6);
}

namespace {

// A gripper at 1 m in front of the camera, moving along x at 2 cm per frame while it turns by
// `turn_deg` per frame about the camera's y axis (its vertical in the image).
struct TurningGripper {
    double turn_deg = 4;
    Eigen::Vector3d position(int f) const { return {0.02 * f, 0, 1}; }
    Eigen::Quaterniond orientation(int f) const {
        return Eigen::Quaterniond(Eigen::AngleAxisd(turn_deg * f * M_PI / 180, Eigen::Vector3d::UnitY()));
    }
    // A point fixed on it, `offset` from the gripper's origin in its own frame.
    Eigen::Vector3f fixedPoint(int f, const Eigen::Vector3d& offset) const {
        return (position(f) + orientation(f) * offset).cast<float>();
    }
    std::deque<GripperSample> samples(int frames) const {
        std::deque<GripperSample> g;
        for (int f = 0; f < frames; ++f) g.push_back({f / 10.0, position(f), orientation(f)});
        return g;
    }
};

}  // namespace

TEST(MotionFilter, APointFixedOnATurningGripperIsKeptAndOneThatOnlyTranslatesIsNot) {
    TurningGripper g;
    const int frames = 8;
    std::deque<GripperSample> reported = g.samples(frames);
    std::deque<PathPoint> arm, onObject, translating;
    const Eigen::Vector3d armOffset(0, -0.06, 0), objectOffset(0.05, 0.03, -0.04);
    for (int f = 0; f < frames; ++f) {
        arm.push_back({f, f / 10.0, g.fixedPoint(f, armOffset)});
        onObject.push_back({f, f / 10.0, g.fixedPoint(f, objectOffset)});
        // The same path as the object point's last position, moved only by the gripper's translation.
        Eigen::Vector3d last = g.position(frames - 1) + g.orientation(frames - 1) * objectOffset;
        translating.push_back({f, f / 10.0, (last + g.position(f) - g.position(frames - 1)).cast<float>()});
    }
    MotionFilter filter({}, std::nullopt, std::nullopt);
    Trajectory a = trajectory(1, arm), t = trajectory(2, onObject), u = trajectory(3, translating);
    // Against the arm's trajectories, with the gripper's reported rotation taken into account.
    auto kept = filter.distanceToArm(t, {&a}, reported);
    auto dropped = filter.distanceToArm(u, {&a}, reported);
    ASSERT_TRUE(kept && dropped);
    EXPECT_NEAR(*kept, 0.0, 1e-5);
    EXPECT_LE(*kept, filter.threshold_m());
    EXPECT_GT(*dropped, filter.threshold_m());
    // Eq. 2 without the rotation would drop the point fixed on the gripper too.
    EXPECT_GT(*normalisedPathDistance(onObject, arm, 3), filter.threshold_m());
    // Against the reported gripper pose itself (motion.reference=kinematics).
    EXPECT_NEAR(*kinematicPathDistance(onObject, reported, 3, 0.0, 0.01), 0.0, 1e-5);
    EXPECT_GT(*kinematicPathDistance(translating, reported, 3, 0.0, 0.01), filter.threshold_m());
}

TEST(MotionFilter, WithoutATurnTheRigidComparisonIsEqTwo) {
    TurningGripper still;
    still.turn_deg = 0;
    auto a = line(0, 10, {0, 0, 1}, {0.01f, 0, 0});
    auto b = line(0, 10, {0.3f, 0.2f, 1.1f}, {0.012f, 0.001f, 0});
    std::deque<GripperSample> reported = still.samples(10);
    EXPECT_EQ(*normalisedPathDistance(a, b, 3, &reported), *normalisedPathDistance(a, b, 3));
}

TEST(MotionFilter, WithTheArmOutOfViewTheReportedGripperPathJudges) {
    // The gripper moves right; no arm trajectory is in view (behind the object, out of the
    // image). A point on the held object moves with the reported gripper and is kept, a second
    // object moving up is dropped.
    std::deque<GripperSample> reported;
    for (int f = 0; f < 10; ++f) reported.push_back({f / 10.0, Eigen::Vector3d(0.01 * f, 0, 1)});
    Trajectory held = trajectory(1, line(0, 10, {0.1f, 0.05f, 0.95f}, {0.01f, 0, 0}));
    Trajectory other = trajectory(2, line(0, 10, {0.3f, 0, 1}, {0, -0.01f, 0}));
    MotionFilter filter({}, std::nullopt, std::nullopt);
    auto onHeld = filter.judge(held, {}, reported), onOther = filter.judge(other, {}, reported);
    EXPECT_TRUE(onHeld.byGripperPath);
    EXPECT_NEAR(onHeld.distance_m, 0.0, 1e-6);
    EXPECT_TRUE(onHeld.kept);
    EXPECT_FALSE(onOther.kept);
    // An arm trajectory in view is the reference, as in the paper.
    Trajectory arm = trajectory(3, line(0, 10, {0, 0, 1}, {0.01f, 0, 0}));
    auto byArm = filter.judge(held, {&arm}, reported);
    EXPECT_FALSE(byArm.byGripperPath);
    EXPECT_TRUE(byArm.kept);
    // An arm trajectory in view that shares too few frames: the paper's rule, not compared and
    // dropped (it cannot be shown to move with the arm).
    Trajectory brief = trajectory(4, line(8, 2, {0, 0, 1}, {0.01f, 0, 0}));
    auto unshown = filter.judge(held, {&brief}, reported);
    EXPECT_TRUE(std::isnan(unshown.distance_m));
    EXPECT_FALSE(unshown.kept);
    // The paper's rule with no arm in view: nothing to judge by, kept.
    MotionParams paper;
    paper.kinematics_fallback = false;
    auto unjudged = MotionFilter(paper, std::nullopt, std::nullopt).judge(other, {}, reported);
    EXPECT_TRUE(std::isnan(unjudged.distance_m));
    EXPECT_TRUE(unjudged.kept);
}

TEST(MotionFilter, AFeatureJudgedByTheGripperPathSaysSoAndKeepsItThroughTheStore) {
    SnapshotFeature f;
    f.pathDistance_m = 0.004f, f.pathFrames = 6, f.pathByGripper = true;
    f.label = labelWith(f, true);
    EXPECT_NE(labelReason(f).find("the gripper's reported path"), std::string::npos) << labelReason(f);
    SnapshotFeature stored;
    db::rows::setFlags(stored, db::rows::flagsOf(f));
    EXPECT_TRUE(stored.pathByGripper);
    f.pathByGripper = false;
    EXPECT_NE(labelReason(f).find("from the arm's"), std::string::npos) << labelReason(f);
}
