#pragma once
// The closing check of `heft experiment live`: the object taught live is placed at random poses
// among the clutter of the served rig, recognised through its camera, and the arm's gripper is
// sent to the position recognised, in the arm's base frame through the hand-eye file.
#include "hw/settings.h"
#include "hw/sim/sim_serve_process.h"

#include <nlohmann/json.hpp>

#include <string>

namespace heft::app {

struct PickCheck {
    int placements = 20;
    unsigned seed = 1;
    std::string database, object = "cube", handEye;
    double maxYaw_deg = 180;  // placements turned at most this far from the taught view (a one-aspect model: less)
};

// `rig`: a served rig with an empty gripper. The JSON of the contract's `pick` key.
nlohmann::json runPickCheck(const PickCheck& check, const hw::sim::SimServeProcess& rig, const hw::Settings& settings);

}  // namespace heft::app
