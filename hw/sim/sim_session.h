#pragma once
// What a teaching session on the simulated rig needs from the rig, shared by the CLI and the GUI.
#include "core/teach/teaching_engine.h"
#include "hw/sim/sim_rig.h"

namespace heft::hw::sim {

// The paper's 18 snapshots along the square.
constexpr int kSnapshotsPerPath = 18;
// The frame rate at which the rig's path yields `snapshots` snapshots of `interval` frames.
double frameRateForSnapshots(const SimParams& sim, int snapshots, int interval);
// The engine's view of the rig: calibration, frame rate, commanded speed, workspace, camera pose.
SessionSetup sessionSetupFor(SimRig& rig, const MotionCommand& motion, SessionKind kind,
                             std::shared_ptr<const ArmDatabase> arm);

}  // namespace heft::hw::sim
