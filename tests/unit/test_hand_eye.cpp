// Hand-eye calibration: the board's pose in rendered views, the degeneracy check, the solve
// against the simulated rig's truth, and the hand-eye file (round trip, another camera refused).
#include "core/calib/hand_eye.h"
#include "core/calib/hand_eye_file.h"
#include "core/error.h"
#include "hw/session/hand_eye_session.h"
#include "hw/sim/sim_rig.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace heft;
namespace fs = std::filesystem;

namespace {

std::unique_ptr<hw::sim::SimRig> boardRig() {
    hw::sim::SimParams p;
    p.object = "board";
    return hw::sim::makeSimRig(p);
}

std::vector<HandEyeSample> renderedSamples(hw::sim::SimRig& rig, const std::vector<Eigen::Isometry3d>& poses) {
    std::vector<HandEyeSample> samples;
    double t = 0;
    for (const auto& T : poses) {
        rig.arm().place(T.translation(), Eigen::Quaterniond(T.linear()));
        HandEyeSample s{"pose " + std::to_string(samples.size() + 1), T, {}, {}};
        rig.renderAt(t += 1, s.left, s.right, nullptr);
        samples.push_back(s);
    }
    return samples;
}

const Eigen::Vector3d kCentre(0, -0.35, 0.33);

}  // namespace

TEST(HandEye, PlansThatCannotDetermineTheCameraAreRefused) {
    hw::sim::SimParams p;
    auto rig = hw::sim::makeSimRig(p);
    const hw::ArmLimits& limits = rig->arm().limits();
    hw::HandEyePlan plan;
    plan.rotateAbout = "none";
    try {
        hw::planHandEyePoses(plan, kCentre, Eigen::Quaterniond::Identity(), limits);
        FAIL() << "pure translations accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pure translations"), std::string::npos) << e.what();
    }
    plan.rotateAbout = "y";
    EXPECT_THROW(hw::planHandEyePoses(plan, kCentre, Eigen::Quaterniond::Identity(), limits), Error);
    plan.rotateAbout = "xz";
    EXPECT_EQ(hw::planHandEyePoses(plan, kCentre, Eigen::Quaterniond::Identity(), limits).size(), 15u);
    plan.rotateAbout = "xq";
    EXPECT_THROW(hw::planHandEyePoses(plan, kCentre, Eigen::Quaterniond::Identity(), limits), Error);
    // A centre that puts poses outside the workspace is named before anything moves.
    plan.rotateAbout = "xyz";
    EXPECT_THROW(hw::planHandEyePoses(plan, Eigen::Vector3d(0.34, -0.35, 0.33), Eigen::Quaterniond::Identity(), limits), Error);
}

TEST(HandEye, TheBoardsPoseInARenderedViewIsTheSimulatorsWithinAMillimetre) {
    auto rig = boardRig();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = kCentre;
    T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    auto samples = renderedSamples(*rig, {T});
    std::string why;
    auto b = measureBoard(samples[0].left, samples[0].right, rig->calibration(), ChessboardSpec{}, why);
    ASSERT_TRUE(b) << why;
    Eigen::Isometry3d truth = rig->baseFromCamera().inverse() * T * rig->gripperFromBoard();
    EXPECT_LT(translationError_mm(b->cameraFromBoard, truth), 1.0);
    EXPECT_LT(rotationError_deg(b->cameraFromBoard, truth), 0.2);
    EXPECT_LT(b->rightError_px, 0.5);
    // A board the camera does not see is said so.
    cv::Mat grey(samples[0].left.size(), CV_8UC3, cv::Scalar(90, 90, 90));
    EXPECT_FALSE(measureBoard(grey, samples[0].right, rig->calibration(), ChessboardSpec{}, why));
    EXPECT_NE(why.find("left image"), std::string::npos) << why;
}

TEST(HandEye, SolvesTheCameraAndTheBoardFromRenderedPoses) {
    auto rig = boardRig();
    hw::HandEyePlan plan;
    auto poses = hw::planHandEyePoses(plan, kCentre, Eigen::Quaterniond::Identity(), rig->arm().limits());
    auto samples = renderedSamples(*rig, poses);
    HandEyeResult r = solveHandEye(samples, rig->calibration(), ChessboardSpec{}, HandEyeLimits{});
    EXPECT_TRUE(r.refused.empty()) << r.refused;
    EXPECT_EQ(r.posesUsed + r.posesSkipped, 15);
    EXPECT_GE(r.posesUsed, 12);
    EXPECT_LT(translationError_mm(r.baseFromCamera, rig->baseFromCamera()), 2.0);
    EXPECT_LT(rotationError_deg(r.baseFromCamera, rig->baseFromCamera()), 0.3);
    EXPECT_LT(translationError_mm(r.gripperFromBoard, rig->gripperFromBoard()), 2.0);
    EXPECT_EQ(r.methods.size(), 7u) << "five calibrateHandEye methods and two robot-world ones";
    EXPECT_LT(r.residual_mm, 1.0);
    // Arm poses that do not fit what the camera saw: over the limits, refused.
    for (auto& s : samples) s.baseFromGripper.translation() += Eigen::Vector3d::Random() * 0.02;
    r = solveHandEye(samples, rig->calibration(), ChessboardSpec{}, HandEyeLimits{});
    EXPECT_FALSE(r.refused.empty());
    // Too few views of the board.
    samples.resize(3);
    EXPECT_THROW(solveHandEye(samples, rig->calibration(), ChessboardSpec{}, HandEyeLimits{}), Error);
}

TEST(HandEye, TheFileRoundTripsAndRefusesAnotherCamera) {
    auto rig = boardRig();
    HandEyeResult r;
    r.baseFromCamera = rig->baseFromCamera();
    r.method = "tsai", r.posesUsed = 14, r.posesSkipped = 1, r.residual_mm = 0.1;
    fs::path dir = fs::temp_directory_path() / ("heft-hand-eye-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "hand_eye.yml").string();
    saveHandEye(handEyeFileFor(r, rig->calibration(), "simulated arm", "sim-serve"), path);
    HandEyeFile f = loadHandEye(path);
    EXPECT_LT(translationError_mm(f.baseFromCamera, r.baseFromCamera), 1e-6);
    EXPECT_EQ(f.method, "tsai");
    EXPECT_EQ(f.posesUsed, 14);
    EXPECT_EQ(handEyeCameraMismatch(f, rig->calibration()), "");
    StereoCalibration other = StereoCalibration::rectified(cv::Size(640, 480), 520, 520, 319.5, 239.5, 0.12);
    EXPECT_NE(handEyeCameraMismatch(f, other).find("another camera"), std::string::npos);
    StereoCalibration bigger = StereoCalibration::rectified(cv::Size(1280, 960), 500, 500, 639.5, 479.5, 0.12);
    EXPECT_NE(handEyeCameraMismatch(f, bigger).find("1280x960"), std::string::npos);
    // A transform that is not rigid names its key.
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto at = text.find("data: [ 1.");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 10, "data: [ 3.");
    std::ofstream(dir / "bad.yml") << text;
    try {
        loadHandEye((dir / "bad.yml").string());
        FAIL() << "a scaled rotation accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("base_from_camera"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}
