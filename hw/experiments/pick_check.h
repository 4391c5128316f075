#pragma once
// The closing check of the live experiment: the object taught live is placed at random poses
// among the clutter of the served rig, recognised through its camera, and the arm's gripper is
// sent to the position recognised, in the arm's base frame through the hand-eye file.
#include "hw/experiments/experiment_hooks.h"
#include "hw/settings.h"
#include "hw/sim/sim_serve_process.h"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace heft::hw::experiments {

struct PickCheck {
    int placements = 20;
    unsigned seed = 1;
    std::string database, object = "cube", handEye;
    double maxYaw_deg = 180;  // placements turned at most this far from the taught view (a one-aspect model: less)
};

struct PickPlacement {
    double x = 0, y = 0, yaw_deg = 0;  // where the object was placed (m, deg)
    size_t framesAgreeing = 0;
    std::vector<std::pair<double, double>> frames;  // each frame's detection: position (mm) and rotation (deg) error
    std::optional<double> positionError_mm, rotationError_deg;  // of the pose sent to the arm, when one was
    bool gripperSent = false;
    std::optional<double> gripperError_mm;  // how near the true object the gripper ended, when sent
    std::string why;                        // why no gripper was sent
};

struct PickResult {
    int placements = 0, recognised = 0, within1cm = 0;
    double medianPositionError_mm = NAN, medianRotationError_deg = NAN, medianGripperError_mm = NAN;
    std::vector<PickPlacement> perPlacement;
    std::optional<std::vector<double>> graspsTaught_deg;  // the live experiment's own model: its grasps
};

// `rig`: a served rig with an empty gripper.
PickResult runPickCheck(const PickCheck& check, const sim::SimServeProcess& rig, const Settings& settings, ExperimentProgress& progress);
nlohmann::json toJson(const PickResult& result);  // the live experiment's `pick`

}  // namespace heft::hw::experiments
