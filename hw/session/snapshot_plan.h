#pragma once
// How many snapshots a session on the simulated rig plans: the snapshot rule along the motion's
// path. One definition for the session (its progress and the bar's total) and for the window's
// label of the whole path, before anything starts.
#include "core/teach/snapshotter.h"
#include "hw/sim/sim_params.h"

namespace heft::hw {

// Frames between snapshots along the motion: turn_interval_frames for the turning motions (they
// turn the gripper all along, hw/motions.cpp), interval_frames for the square (it never turns).
int plannedSnapshotInterval(const SnapshotParams& rule, const sim::SimParams& sim);

// The paper's frame rate gives 18 snapshots per square at interval_frames (a longer motion, such
// as all-aspect's two squares, proportionally more; a turning one more often); at the rig's own
// rate (cameraRate), sim.frame_rate_hz decides. Snapshots are counted in camera frames, so frames
// dropped at the camera's rate do not change the plan (core/teach/snapshotter.h).
int plannedSimSnapshots(const SnapshotParams& rule, const sim::SimParams& sim, bool cameraRate);

}  // namespace heft::hw
