#pragma once
// Options of the simulated rig (the scene's geometry lives in its scene file).
#include "core/params.h"

#include <cstdio>
#include <string>

namespace heft::hw::sim {

#define HEFT_SIM_PARAMS(X)                                                                                        \
    X(int, width, 640, inRange(64, 4096), "px", "Image width of each camera (Bumblebee2: 640) [bound: the CPU renderer takes seconds a frame beyond 4096 px]")                                     \
    X(int, height, 480, inRange(48, 4096), "px", "Image height of each camera (Bumblebee2: 480) [bound: as sim.width]")                                   \
    X(double, focal_px, 500.0, inRange(1, 100000), "px", "Focal length of both rectified cameras [bound: a telescope]")                                   \
    X(double, baseline_m, 0.12, aboveUpTo(0, 10), "m", "Stereo baseline (Bumblebee2: 0.12 m) [bound: larger than any rig]")                                     \
    X(double, frame_rate_hz, 15.0, aboveUpTo(0, 1000), "Hz", "Frames per second")                                                    \
    X(int, seed, 1, noLimit(), "", "Seed of sensor noise and illumination (the scene's textures have their own seed)")      \
    X(std::string, scene, "", noLimit(), "", "Scene description file (empty: the installed scenes/default.yml)")            \
    X(std::string, textures, "", noLimit(), "", "Folder of photographs for textures (empty: the built-in procedural set)")   \
    X(std::string, object, "cube", oneOf("cube|can|none|board"), "", "Held object: cube (7 cm, an image per side), can (6.6 x 12 cm), none, board (a chessboard plate facing the camera: hand-eye calibration)")   \
    X(std::string, board_corners, "9x6", noLimit(), "", "board: inner corners per row and column (COLSxROWS, as heft calibrate-hand-eye --board)") \
    X(double, board_square_m, 0.025, inRange(0.002, 0.2), "m", "board: side of one square (as heft calibrate-hand-eye --square) [bound: a board the gripper can hold]") \
    X(int, object_index, 0, inRange(0, 1000000), "", "Which object of the set: chooses its images [bound: more objects than any set]")                                  \
    X(double, arm_speed_mps, 0.1, inRange(0.005, 10), "m/s", "Gripper speed along the path [bound: slower makes a session of hours]")                                         \
    X(std::string, motion, "square", oneOf("square|turn|all-aspect"), "",                                                    \
      "Teaching motion: square (the paper's, one aspect), turn (the square turning the wrist through a full turn), all-aspect (the turn, then a square tilting towards and away from the camera)") \
    X(double, turn_step_deg, 45.0, inRange(1, 90), "deg", "turn, all-aspect: the wrist's turn per path segment (divides 90)")    \
    X(double, tilt_deg, 70.0, inRange(0, 75), "deg", "all-aspect: tilt towards and away from the camera (the arm's limit: 75)")  \
    X(double, grasp_yaw_deg, 0.0, inRange(-180, 180), "deg",                                                                   \
      "How the fingers hold the object: turned about the gripper's vertical axis by this much (0: they hold a cube's +-x faces; 90: its +-y faces). A cube is held by two faces: a multiple of 90") \
    X(double, grasp_pitch_deg, 0.0, inRange(-180, 180), "deg",                                                                 \
      "... and first tipped about the fingers' axis (x) by this much (90: a cube on its side, its top facing the camera's way; a multiple of 90 for a cube, 0 for a can)") \
    X(double, path_side_m, 0.0, inRange(0, 2), "m", "Side of the square path (0: the scene file's) [bound: larger than the camera sees]")                             \
    X(bool, distractor, false, noLimit(), "", "An object of the same size circles in the middle of the workspace (Table 2)") \
    X(double, distractor_speed_mps, 0.1, inRange(0, 10), "m/s", "Speed of the distractor along its circle [bound: faster than any arm]")                      \
    X(bool, marker, false, noLimit(), "", "A small textured marker on the gripper (Table 3)")                               \
    X(double, noise_sigma, 2.0, inRange(0, 255), "grey levels", "Gaussian sensor noise per pixel and channel [bound: the whole grey range]")                    \
    X(double, illumination_variation, 0.06, inRange(0, 1), "1", "Amplitude of the slow illumination change, fraction of gain")  \
    X(double, illumination_period_s, 9.0, aboveUpTo(0, 1000000), "s", "Period of the slow illumination change [bound: longer than any session]")                         \
    X(double, illumination_flicker, 0.01, inRange(0, 1), "1", "Frame-to-frame random gain change, standard deviation [bound: the whole gain]")          \
    X(double, blur_sigma, 0.6, inRange(0, 20), "px", "Optical blur before the noise [bound: OpenCV's kernel grows with it, and 20 px blurs any texture away]")                                            \
    X(double, gripper_lag_s, 0.0, inRange(0, 10), "s", "Latency of the gripper pose the arm reports [bound: an arm later than this is not connected]")                            \
    X(double, gripper_noise_m, 0.0, inRange(0, 1), "m", "Standard deviation of the noise on the reported gripper position [bound: larger than the workspace]")      \
    X(int, fail_after_frames, 0, inRange(0, 100000000), "frames", "Fault injection: the camera stops delivering after this many frames (0: never) [bound: longer than any session]")

struct SimParams {
    HEFT_SIM_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "sim.");
    void validate() const;  // throws heft::Error
    // sim.board_corners as numbers; throws heft::Error naming the value when it is not COLSxROWS.
    std::pair<int, int> boardCorners() const;
};

// The grasps, in turn, that show every side of a held cube whole (sim.grasp_yaw_deg,
// sim.grasp_pitch_deg): the fingers hide the middle of the two faces they hold, and a face turned
// away is learned well only in a grasp that shows it at another wrist yaw; the palm hides the top,
// which the last grasp, the cube tipped on its side, shows as a side face (and the bottom with it).
// `heft experiment aspects` teaches them all by default and the window's "Add a grasp" takes the
// next one. A can is held upright only (sim.grasp_pitch_deg 0).
struct GraspAngles {
    double yaw_deg = 0, pitch_deg = 0;
};
// "at 90 deg", or "yaw 0 deg, pitch 90 deg" when tipped: a grasp as progress lines name it.
inline std::string graspText(const GraspAngles& g) {
    char t[48];
    std::snprintf(t, sizeof t, g.pitch_deg != 0 ? "yaw %g deg, pitch %g deg" : "at %g deg", g.yaw_deg, g.pitch_deg);
    return t;
}
inline constexpr GraspAngles kAllSidesGrasps[] = {{0, 0}, {90, 0}, {180, 0}, {-90, 0}, {0, 90}};

}  // namespace heft::hw::sim
