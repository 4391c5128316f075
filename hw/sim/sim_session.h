#pragma once
// What a teaching session on the simulated rig needs from the rig, shared by the CLI and the GUI.
#include "core/teach/teaching_engine.h"
#include "hw/recording.h"
#include "hw/sim/sim_rig.h"

namespace heft::hw::sim {

// The paper's 18 snapshots along the square.
constexpr int kSnapshotsPerPath = 18;
// The frame rate at which the rig's path yields `snapshots` snapshots of `interval` frames.
double frameRateForSnapshots(const SimParams& sim, int snapshots, int interval);
// The engine's view of the rig: calibration, frame rate, commanded speed, workspace, camera pose.
SessionSetup sessionSetupFor(SimRig& rig, const MotionCommand& motion, SessionKind kind,
                             std::shared_ptr<const ArmDatabase> arm);

// What a recording of `source` must say so that `heft teach --source recording:DIR` can replay it:
// description and frame rate, and for the simulated rig (`rig`, or null) the camera's pose, the
// commanded arm speed and the workspace. Real arms add theirs (cmd_record).
RecordingMeta recordingMetaFor(const StereoSource& source, const SimRig* rig);

}  // namespace heft::hw::sim
