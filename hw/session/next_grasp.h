#pragma once
// The window's "Add a grasp" on the simulated rig: which way the fingers hold a taught object
// next, so that its sessions together show every side whole (sim::kAllSidesGrasps).
#include "core/db/object_database.h"
#include "core/recog/recognition_params.h"
#include "hw/sim/sim_params.h"

#include <optional>
#include <string>

namespace heft::hw {

// The first of kAllSidesGrasps that none of the object's stored sessions was taught in, by each
// session's recorded sim.grasp_yaw_deg and sim.grasp_pitch_deg (a session that records neither
// was taught at 0, 0); the tipped ones only for a cube (sim.object: a can is held upright). None
// when every one was, or when `sim` holds a grasp the operator chose (either angle set), which
// then stands.
std::optional<sim::GraspAngles> nextAllSidesGrasp(const sim::SimParams& sim, const db::ObjectDatabase& database,
                                                  const std::string& object);

// After a session that added a grasp: what became of the object's later grasps in its model
// (core/recog/object_model.h describeGrasps), built as recognition builds it. Empty for one grasp.
std::string graspsNote(const db::ObjectDatabase& database, const std::string& object, const RecognitionParams& recog);

}  // namespace heft::hw
