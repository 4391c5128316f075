#include "core/eval/scorer.h"
#include "hw/resources.h"
#include "hw/sim/sim_rig.h"

#include "core/error.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <filesystem>

#include <set>

using namespace heft;
using namespace heft::hw::sim;

namespace {
std::unique_ptr<SimRig> rig(SimParams p = {}) {
    auto r = makeSimRig(p);
    r->arm().execute(r->defaultMotion());
    return r;
}
}  // namespace

TEST(SimRig, IsABumblebeeLikeRectifiedPair) {
    auto r = rig();
    EXPECT_EQ(r->calibration().imageSize(), cv::Size(640, 480));
    EXPECT_DOUBLE_EQ(r->calibration().baseline_m(), 0.12);
    EXPECT_DOUBLE_EQ(r->calibration().fx(), 500);
    EXPECT_FALSE(r->calibration().needsRemap());
    EXPECT_DOUBLE_EQ(r->frameRate_hz(), 15);
    auto f = r->next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->left.size(), cv::Size(640, 480));
    EXPECT_EQ(f->left.type(), CV_8UC3);
    EXPECT_EQ(f->index, 0);
    ASSERT_TRUE(f->arm);
    auto g = r->next();
    EXPECT_NEAR(g->time_s, 1.0 / 15, 1e-12);
}

TEST(SimRig, DeterministicPerSeed) {
    SimParams a;
    a.seed = 5;
    auto r1 = rig(a), r2 = rig(a);
    auto f1 = r1->next(), f2 = r2->next();
    EXPECT_EQ(cv::norm(f1->left, f2->left, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(f1->right, f2->right, cv::NORM_INF), 0);
    a.seed = 6;
    auto r3 = rig(a);
    auto f3 = r3->next();
    EXPECT_GT(cv::norm(f1->left, f3->left, cv::NORM_L1), 0);  // other noise
}

TEST(SimRig, GroundTruthShowsTheHeldObjectWhereTheGripperIs) {
    auto r = rig();
    auto f = r->next();
    const GroundTruth* gt = r->groundTruth();
    ASSERT_NE(gt, nullptr);
    const auto& cam = r->leftCamera();
    Eigen::Vector3d g = cam.R_cw * r->arm().truePosition() + cam.t_cw;
    cv::Point2f px(float(cam.fx * g.x() / g.z() + cam.cx), float(cam.fy * g.y() / g.z() + cam.cy));
    uint16_t id = eval::Scorer::surfaceAt(*gt, px);
    const Surface* s = nullptr;
    for (const auto& sf : *r->surfaces())
        if (sf.id == id) s = &sf;
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->cls, SurfaceClass::HeldObject) << s->name;
    // Every class of the scene appears in the label image of a frame.
    std::set<SurfaceClass> seen;
    for (int y = 0; y < 480; y += 2)
        for (int x = 0; x < 640; x += 2) {
            uint16_t l = eval::Scorer::surfaceAt(*gt, cv::Point2f(float(x), float(y)));
            if (l) seen.insert((*r->surfaces())[l - 1].cls);
        }
    for (auto c : {SurfaceClass::Background, SurfaceClass::Table, SurfaceClass::Arm, SurfaceClass::Gripper,
                   SurfaceClass::HeldObject})
        EXPECT_TRUE(seen.count(c)) << surfaceClassName(c);
    EXPECT_FALSE(seen.count(SurfaceClass::Distractor));
    EXPECT_FALSE(seen.count(SurfaceClass::Marker));
}

TEST(SimRig, DistractorMarkerAndEmptyGripperOptions) {
    SimParams p;
    p.distractor = true;
    p.marker = true;
    auto r = rig(p);
    r->next();
    std::set<SurfaceClass> seen;
    for (int y = 0; y < 480; y += 2)
        for (int x = 0; x < 640; x += 2) {
            uint16_t l = eval::Scorer::surfaceAt(*r->groundTruth(), cv::Point2f(float(x), float(y)));
            if (l) seen.insert((*r->surfaces())[l - 1].cls);
        }
    EXPECT_TRUE(seen.count(SurfaceClass::Distractor));
    EXPECT_TRUE(seen.count(SurfaceClass::Marker));
    SimParams none;
    none.object = "none";
    auto e = rig(none);
    for (const auto& s : *e->surfaces()) EXPECT_NE(s.cls, SurfaceClass::HeldObject);
    SimParams bad;
    bad.object = "banana";
    EXPECT_THROW(makeSimRig(bad), Error);
}

TEST(SimRig, PhotographicTexturesFromAFolder) {
    std::string dir = std::string(HEFT_SHARED_DATA) + "/textures";
    if (!std::filesystem::exists(dir)) GTEST_SKIP() << dir << " is absent";
    SimParams p;
    p.textures = dir;
    auto r = rig(p);
    EXPECT_NE(r->description().find(dir), std::string::npos);
    auto f = r->next();
    cv::Scalar mean, sd;
    cv::meanStdDev(f->left, mean, sd);
    EXPECT_GT(sd[0], 20);  // real texture, not a blank image
    p.textures = "/nonexistent/folder";
    EXPECT_THROW(makeSimRig(p), Error);
}

TEST(SimRig, ObjectsHaveDistinctImages) {
    SimParams a, b;
    b.object_index = 1;
    auto r0 = rig(a), r1 = rig(b);
    auto f0 = r0->next(), f1 = r1->next();
    // Same scene, same noise seed: only the held object differs.
    cv::Mat diff;
    cv::absdiff(f0->left, f1->left, diff);
    EXPECT_GT(cv::countNonZero(diff.reshape(1) > 40), 100);
}

namespace {
// The surface the left camera sees at the gripper's reference point (the held cube's centre).
const Surface& surfaceAtTheGripper(SimRig& r) {
    const auto& cam = r.leftCamera();
    Eigen::Vector3d g = cam.R_cw * r.arm().truePosition() + cam.t_cw;
    cv::Point2f px(float(cam.fx * g.x() / g.z() + cam.cx), float(cam.fy * g.y() / g.z() + cam.cy));
    uint16_t id = eval::Scorer::surfaceAt(*r.groundTruth(), px);
    EXPECT_GT(id, 0);
    return (*r.surfaces())[id - 1];
}

std::set<SurfaceClass> classesSeen(SimRig& r) {
    std::set<SurfaceClass> seen;
    for (int y = 0; y < 480; y += 2)
        for (int x = 0; x < 640; x += 2)
            if (uint16_t l = eval::Scorer::surfaceAt(*r.groundTruth(), cv::Point2f(float(x), float(y))))
                seen.insert((*r.surfaces())[l - 1].cls);
    return seen;
}
}  // namespace

// The face of the held cube the camera sees at the gripper, the cube held in the grasp given.
std::string faceInFront(double graspYaw_deg, double graspPitch_deg) {
    SimParams p;
    p.grasp_yaw_deg = graspYaw_deg, p.grasp_pitch_deg = graspPitch_deg;
    auto r = rig(p);
    r->next();
    const Surface& s = surfaceAtTheGripper(*r);
    EXPECT_EQ(s.cls, SurfaceClass::HeldObject) << s.name;
    return s.name;
}

TEST(SimRig, AnotherGraspTurnsTheCubeInTheFingers) {
    const std::string front = faceInFront(0, 0), turned = faceInFront(90, 0), tipped = faceInFront(0, 90);
    EXPECT_NE(front, turned) << "a quarter turn in the grasp shows the camera another face";
    EXPECT_NE(tipped, front) << "tipped on its side in the grasp: the top or bottom faces the camera";
    EXPECT_NE(tipped, turned);
    SimParams edge;
    edge.grasp_yaw_deg = 45;
    EXPECT_THROW(edge.validate(), Error) << "fingers on a cube's edges";
    SimParams can;
    can.object = "can", can.grasp_yaw_deg = 45;
    EXPECT_NO_THROW(can.validate()) << "a can may be held any way round";
    can.grasp_pitch_deg = 90;
    EXPECT_THROW(can.validate(), Error) << "a can is held upright";
    SimParams tippedEdge;
    tippedEdge.grasp_pitch_deg = 30;
    EXPECT_THROW(tippedEdge.validate(), Error);
}

TEST(SimRig, AnObjectAloneIsDrawnWithoutTheArm) {
    auto r = rig();
    r->hideArm();
    r->next();
    EXPECT_EQ(surfaceAtTheGripper(*r).cls, SurfaceClass::HeldObject);
    std::set<SurfaceClass> seen = classesSeen(*r);
    EXPECT_FALSE(seen.count(SurfaceClass::Arm));
    EXPECT_FALSE(seen.count(SurfaceClass::Gripper));
    EXPECT_TRUE(seen.count(SurfaceClass::Table));
}
