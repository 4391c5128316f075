#pragma once
// The simulated rig a session runs on, by the session's rules: one definition for the teaching
// session (`heft train-arm`, `heft teach`, the window) and for `heft record`, whose recordings
// replay as those sessions.
#include "core/session_kind.h"
#include "core/teach/snapshotter.h"
#include "hw/sim/sim_params.h"

namespace heft::hw {

// Arm training shows the arm alone: no held object, no distractor, no marker (in Table 3 the
// marker is what the arm database has never seen); an object session's gripper must hold one
// (heft::Error otherwise). Without the camera's own rate (cameraRate false) the frame rate gives
// the paper's 18 snapshots per square at snapshot.interval_frames.
sim::SimParams sessionRig(sim::SimParams sim, SessionKind kind, bool cameraRate, const SnapshotParams& rule);

}  // namespace heft::hw
