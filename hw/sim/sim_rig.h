#pragma once
// The simulated stereo rig with an arm: the default source. Renders a rectified pair like the
// paper's Bumblebee2 (640x480, 0.12 m baseline, ~500 px focal) of a cluttered table-top scene,
// the arm holding an object and moving it, with sensor noise, blur and illumination changes, and
// produces per-frame ground truth (surface labels and depth of the left image).
#include "hw/sim/renderer.h"
#include "hw/sim/scene.h"
#include "hw/sim/sim_arm.h"
#include "hw/sim/sim_params.h"
#include "hw/sim/texture_set.h"
#include "hw/stereo_source.h"

#include <memory>
#include <random>

namespace heft::hw::sim {

// Another object of the set standing still in the scene (test scenes: clutter that occludes).
// The held object's turn in the grasp (sim.grasp_pitch_deg about x, then sim.grasp_yaw_deg about
// z): the object's frame in the gripper's.
Eigen::Matrix3d graspRotation(const SimParams& params);

struct ClutterObject {
    int objectIndex = -1;       // which object's images (as sim.object_index); -1: an unknown object
                                // with images of the background's (never those of the set's objects)
    Eigen::Vector3d centre_m;   // world frame
    double yaw_deg = 0;         // about the vertical
    double pitch_deg = 0;       // then about the world x axis (across the camera's view): > 0 shows the top
};

class SimRig : public StereoSource {
public:
    // Throws heft::Error on an unknown object kind or bad parameters.
    SimRig(SceneDescription scene, SimParams params, std::shared_ptr<const TextureSet> textures);

    std::string description() const override;
    const StereoCalibration& calibration() const override { return calib_; }
    double frameRate_hz() const override { return params_.frame_rate_hz; }
    std::optional<StereoFrame> next() override;
    const GroundTruth* groundTruth() const override { return &truth_; }
    const std::vector<Surface>* surfaces() const override { return &surfaces_; }

    SimArm& arm() { return *arm_; }
    const SimArm& arm() const { return *arm_; }
    const SceneDescription& scene() const { return scene_; }
    const SimParams& params() const { return params_; }
    // The paper's square path at the configured speed (what `heft demo` and sim-record run).
    MotionCommand defaultMotion() const;
    // Pose of the left camera in the world (X_cam = R X_world + t).
    const PinholeCamera& leftCamera() const { return left_; }
    // Truth for hand-eye calibration: the left camera in the arm's base frame (the world), and
    // with sim.object board, the board's frame (OpenCV's: origin at the first inner corner) in
    // the gripper's (the reported arm pose).
    Eigen::Isometry3d baseFromCamera() const;
    Eigen::Isometry3d gripperFromBoard() const;
    // Places cubes of other objects in the scene; their surfaces are Distractor-class, named
    // "clutter cube k face f" (k = -1: unknown). Returns the surface ids of each object's faces.
    std::vector<std::vector<uint16_t>> addClutter(const std::vector<ClutterObject>& objects);
    // The objects placed in the scene now, in place of those placed before (sim-serve's /place):
    // the scene as built, plus these.
    void setPlacedObjects(const std::vector<ClutterObject>& objects);
    // Test views of an object lying in clutter: the held object alone where the gripper holds it,
    // the arm, gripper and marker not drawn.
    void hideArm() { armShown_ = false; }
    // The arm advanced to time t (of the running motion) and that frame rendered, with truth.
    StereoFrame frameAt(double t);
    // Renders the scene as it is at time t without advancing (for benchmarks).
    void renderAt(double t, cv::Mat& left, cv::Mat& right, GroundTruth* truth);

private:
    uint16_t addSurface(SurfaceClass cls, const std::string& name);
    unsigned sessionSeed() const;
    void buildStatic();
    void buildDynamic(double t, std::vector<Facet>& out) const;
    struct BoardPlate {
        Eigen::Vector3d centre;
        double width_m, height_m;
    };
    static constexpr double kBoardAhead_m = 0.025;  // the plate's face in front of the held object's centre
    static constexpr double kBoardDrop_m = 0.05;    // and its centre below it, clear of the palm
    BoardPlate boardPlate(const Eigen::Vector3d& heldCentre) const;
    void addHeldObject(std::vector<Facet>& out, const Eigen::Vector3d& centre, bool can, double halfHeight) const;
    void addObjectShape(std::vector<Facet>& out, const Eigen::Vector3d& centre, bool can, double halfHeight,
                        const std::vector<TextureSlot>& tex, const std::vector<uint16_t>& surf) const;
    void addArm(std::vector<Facet>& out, const Eigen::Vector3d& palm, const Eigen::Vector3d& ref, const Eigen::Matrix3d& R,
                bool turned) const;
    void addLink(std::vector<Facet>& out, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width,
                 int linkIndex) const;
    cv::Mat finish(const cv::Mat& colour, std::mt19937& rng) const;
    double gainAt(double t, std::mt19937& rng) const;

    SceneDescription scene_;
    SimParams params_;
    bool armShown_ = true;
    std::shared_ptr<const TextureSet> textures_;
    Renderer renderer_;
    StereoCalibration calib_;
    PinholeCamera left_, right_;
    std::unique_ptr<SimArm> arm_;
    std::vector<Surface> surfaces_;
    std::vector<Facet> static_;
    // The static facets' rasters in each camera, kept from frame to frame (the cameras and the
    // static scene do not move); emptied when the static scene grows (addClutter).
    std::vector<FacetRaster> leftRasters_, rightRasters_;
    // Texture slots and surface ids of the moving parts, fixed at construction.
    std::vector<std::vector<TextureSlot>> linkTex_;
    std::vector<TextureSlot> palmTex_, fingerTex_, objectTex_, distractorTex_;
    TextureSlot markerTex_, boardTex_, boardBackTex_;
    uint16_t boardSurf_ = 0;
    uint16_t linkSurf_[4] = {}, palmSurf_ = 0, fingerSurf_ = 0, markerSurf_ = 0, distractorSurf_ = 0;
    std::vector<uint16_t> objectSurf_;
    int64_t index_ = 0;
    GroundTruth truth_;
    std::optional<std::pair<size_t, size_t>> placedFrom_;  // static facets and surfaces before setPlacedObjects
};

// A rig from settings: resolves the scene file and (unless given one loaded for the same params)
// the texture set. Throws heft::Error.
std::unique_ptr<SimRig> makeSimRig(const SimParams& params, std::shared_ptr<const TextureSet> textures = nullptr);
// The scene file the params name (or the installed default).
SceneDescription loadScene(const SimParams& params);
// The texture set the params name (folder of photos, or the procedural set), plus the scene's
// materials.
std::shared_ptr<const TextureSet> loadTextures(const SimParams& params, const SceneDescription& scene);

}  // namespace heft::hw::sim
