#pragma once
// The simulated RGB-D rig of paper 2: a Kinect-like depth sensor (640x480, depth noise growing
// with distance, disparity quantisation, holes at depth edges and random drop-outs) rigidly
// mounted with a high-resolution colour camera (1600x1200), their extrinsics calibrated (known),
// looking down at a table. Scenes place textured boxes and cylinders at random positions,
// rotations and distances, close enough to occlude each other. Ground truth (the object behind each
// depth point and each camera pixel) is for evaluation only. Deterministic per seed.
#include "core/params.h"
#include "core/rgbd/rgbd_pipeline.h"
#include "core/rgbd/table_top.h"
#include "hw/sim/renderer.h"
#include "hw/sim/texture_set.h"

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <memory>
#include <string>
#include <vector>

namespace heft::hw::sim {

#define HEFT_RGBD_SIM_PARAMS(X)                                                                                  \
    X(int, objects, 18, inRange(2, 60), "count", "Objects in the simulated set (paper: 18)")                                    \
    X(int, depth_width, 640, inRange(32, 16384), "px", "Depth sensor resolution")                                                   \
    X(int, depth_height, 480, inRange(32, 16384), "px", "Depth sensor resolution")                                                  \
    X(double, depth_focal_px, 525.0, inRange(1, 100000), "px", "Depth sensor focal length (Kinect: 525) [bound: a telescope]")                           \
    X(int, camera_width, 1600, inRange(32, 16384), "px", "High-resolution camera resolution")                                       \
    X(int, camera_height, 1200, inRange(32, 16384), "px", "High-resolution camera resolution")                                      \
    X(double, camera_focal_px, 1400.0, inRange(1, 100000), "px", "High-resolution camera focal length [bound: a telescope]")                             \
    X(double, camera_offset_m, 0.06, inRange(-10, 10), "m", "The camera sits this far right of the depth sensor (same mount) [bound: larger than any mount]")    \
    X(double, height_m, 0.62, aboveUpTo(0.2, 10), "m", "Sensor height above the table [bound: beyond any depth sensor]")                                             \
    X(double, distance_m, 0.15, inRange(0, 10), "m", "Horizontal distance from the sensor to the scene centre (small: nearly top-down) [bound: beyond any depth sensor]") \
    X(bool, depth_noise, true, noLimit(), "", "Kinect depth noise, quantisation and holes (off: exact depth)")             \
    X(double, dropout, 0.01, inRange(0, 0.5), "fraction", "Depth points lost at random")                                         \
    X(double, image_noise, 2.0, inRange(0, 255), "grey levels", "Gaussian noise of the colour images [bound: the whole grey range]")                           \
    X(std::string, textures, "", noLimit(), "", "Folder of photographs for the objects (empty: the built-in procedural set)")

struct RgbdSimParams {
    HEFT_RGBD_SIM_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "rgbd_sim.");
    void validate() const;  // throws heft::Error
};

// One object of the set: a textured box or an upright cylinder.
struct RgbdObjectModel {
    std::string name;
    bool cylinder = false;
    Eigen::Vector3d size_m;  // box: x y z extents; cylinder: diameter, diameter, height
    std::vector<TextureSlot> faces;  // box: 6 faces; cylinder: side, cap
};

struct PlacedObject {
    int model = 0;
    Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();  // on the table, scene frame (table centre origin)
    double yaw_deg = 0;
};

// One capture of the two sensors.
struct RgbdCapture {
    Cloud cloud;       // organised, depth sensor frame (x right, y down, z forward), metres, NaN = hole
    cv::Mat image;     // the high-resolution camera's BGR 8-bit image
    PinholeCamera depthCamera, imageCamera;  // intrinsics (and their world poses)
    Eigen::Isometry3d imageFromDepth;        // the calibrated extrinsics: X_image = T X_depth
    // Ground truth, for evaluation: object index + 1 per depth point and per image pixel (0: none).
    std::vector<uint16_t> pointObject;
    cv::Mat imageObject;  // CV_16UC1
    // What the pipeline sees of it (no ground truth).
    RgbdFrame frame() const;
};

class RgbdSimulator {
public:
    RgbdSimulator(RgbdSimParams params, unsigned seed);
    const std::vector<RgbdObjectModel>& objects() const { return models_; }
    const RgbdSimParams& params() const { return params_; }
    // Object `model` alone near the middle of the table, at a random rotation (a training view).
    std::vector<PlacedObject> trainingScene(int model, unsigned seed) const;
    // `count` distinct objects at random positions, rotations and distances, packed so that they
    // occlude each other from the sensors.
    std::vector<PlacedObject> clutteredScene(int count, unsigned seed) const;
    RgbdCapture capture(const std::vector<PlacedObject>& scene, unsigned seed) const;

private:
    void addObject(std::vector<Facet>& facets, const PlacedObject& p, uint16_t surfaceBase) const;
    RgbdSimParams params_;
    std::shared_ptr<TextureSet> textures_;
    std::vector<RgbdObjectModel> models_;
    int tableMaterial_ = 0;
    PinholeCamera depth_, image_;
};

}  // namespace heft::hw::sim
