#pragma once
// The scenes of paper 1's Figure 8 on the simulated rig: each taught object's rig, the manual
// baseline's snapshots (the ground truth's mask of the held object stands for a person's outline),
// and the cluttered test scenes (the object held among unknown boxes, one of them hiding part of
// it), labelled by the simulator. `heft experiment fig8` runs them.
#include "core/db/records.h"
#include "core/teach/snapshot.h"
#include "hw/settings.h"
#include "hw/sim/sim_rig.h"
#include "hw/sim/texture_set.h"

#include <memory>
#include <string>
#include <vector>

namespace heft::hw::sim {

// One object of the experiment: cubes and cans alternately, each with its own images.
struct Fig8Object {
    std::string name, shape;
    int index = 0;
};

SimParams fig8ObjectParams(const hw::Settings& settings, const Fig8Object& object);
// A rig for one object at the teaching session's frame rate, its motion running.
std::unique_ptr<SimRig> fig8Rig(const hw::Settings& settings, const Fig8Object& object, bool nativeRate,
                                std::shared_ptr<const TextureSet> textures, int seed);
// The manual baseline's snapshot: every stereo feature of the frame the ground truth puts on the
// held object, as a person outlining the object in that image would keep.
Snapshot fig8ManualSnapshot(const hw::Settings& settings, SimRig& rig, const Snapshot& autoSnapshot);
// Test scene k of objects[target]: the target held at a random point of its path, `occlusion` of
// its width hidden by a box in front, two more beside it; labels 0 background, 1 arm, 2 + i object i.
db::TestImage fig8TestScene(const hw::Settings& settings, const std::vector<Fig8Object>& objects, size_t target, int k,
                            double occlusion, bool nativeRate, std::shared_ptr<const TextureSet> textures);

// The views of `heft experiment aspects` (issue 22): objects[target] at the path's centre, turned
// to `yaw_deg` about the vertical, then tilted by `pitch_deg` about the camera's horizontal axis
// (> 0 shows the top), two unknown boxes beside it; labelled as fig8's scenes. `held`: in the
// gripper, the wrist turned (the fingers hide the faces they hold); otherwise the object alone,
// as one lying in clutter. `cameraFromObject` gets the object's true pose in the left camera frame
// (its frame: the gripper's when held at sim.grasp_yaw_deg 0, as the all-aspect model's).
db::TestImage aspectTestScene(const hw::Settings& settings, const std::vector<Fig8Object>& objects, size_t target,
                              double yaw_deg, double pitch_deg, bool held, std::shared_ptr<const TextureSet> textures,
                              Eigen::Isometry3d& cameraFromObject);

}  // namespace heft::hw::sim
