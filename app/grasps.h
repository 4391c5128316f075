#pragma once
// Grasps on the simulated rig as the command line names them: "YAW" or "YAW/PITCH" in degrees
// (sim.grasp_yaw_deg, sim.grasp_pitch_deg), comma separated: `heft teach --grasps` and
// `heft experiment aspects --grasps` read them the same way.
#include "hw/sim/sim_params.h"

#include <string>
#include <vector>

namespace heft::app {

// hw::sim::kAllSidesGrasps as a --grasps list: "0,90,180,-90,0/90".
std::string allSidesGraspList();

struct Grasp {
    double yaw = 0, pitch = 0;  // sim.grasp_yaw_deg, sim.grasp_pitch_deg
    std::string text() const;   // "at 90 deg", "yaw 0 deg, pitch 90 deg"
};

// Comma separated angles in degrees (-360..360); throws heft::Error naming --option and the item.
std::vector<double> anglesFrom(const std::string& text, const char* option);

// Every grasp of `list`, each checked by the rig's own rule for `sim` (its object) before anything
// moves; throws heft::Error naming --grasps and the grasp.
std::vector<Grasp> graspsFrom(const std::string& list, const hw::sim::SimParams& sim);

}  // namespace heft::app
