#pragma once
// The simulated scene as described in a file (resources/scenes/*.yml, OpenCV YAML): camera
// placement, table, wall, cluttered background, arm and gripper geometry, object sizes, the
// square path, workspace limits, distractor and marker placement. World frame: metres, z up.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace heft::hw::sim {

struct BackgroundItem {
    enum class Type { Box, Cylinder } type = Type::Box;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // on the table, x y
    Eigen::Vector3d size = Eigen::Vector3d::Zero();    // box extent
    double radius = 0, height = 0;                      // cylinder
    double yaw_deg = 0;
};

struct SceneDescription {
    std::string path;  // where it was read from
    unsigned textureSeed = 7;
    Eigen::Vector3d cameraPosition, cameraLookAt;
    Eigen::Vector3d backgroundColour{60, 60, 60};
    Eigen::Vector2d tableCentre, tableSize;
    double tableEdgeHeight = 0.04;
    double tableContrast = 0.3;                       // relative contrast of the top's grain
    Eigen::Vector3d tableColour{90, 120, 150};        // BGR of the top's material
    double wallY = 1.0;
    Eigen::Vector2d wallX, wallZ;
    int wallTilesX = 4, wallTilesZ = 3;
    double posterFill = 1.0;  // fraction of its tile a poster covers (1: posters edge to edge)
    std::vector<BackgroundItem> background;
    Eigen::Vector3d armBase;
    double shoulderHeight = 0.5, upperLength = 0.5, foreLength = 0.45, wristLength = 0.08, linkWidth = 0.07;
    Eigen::Vector3d palm;
    double fingerLength = 0.09, fingerThickness = 0.015, fingerDepth = 0.035;
    double objectGap = 0.03;  // between the palm and the held object's top
    bool fingersTextured = false;  // photo texture on the fingers, or plain machined metal
    double cubeSize = 0.07, canRadius = 0.033, canHeight = 0.12;
    Eigen::Vector3d pathCentre;
    double pathSide = 0.5;
    Eigen::Vector3d workspaceMin, workspaceMax;
    double maxSpeed_mps = 0.25;
    Eigen::Vector3d distractorCentre;
    double distractorRadius = 0.1;
    Eigen::Vector2d markerSize{0.05, 0.03};

    // Throws heft::Error naming the file and the missing or malformed entry.
    static SceneDescription load(const std::string& path);
};

}  // namespace heft::hw::sim
