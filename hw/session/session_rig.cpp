#include "hw/session/session_rig.h"

#include "core/error.h"
#include "hw/sim/sim_session.h"

namespace heft::hw {

sim::SimParams sessionRig(sim::SimParams sim, SessionKind kind, bool cameraRate, const SnapshotParams& rule) {
    if (kind == SessionKind::ArmTraining) sim.object = "none", sim.distractor = false, sim.marker = false;
    else if (sim.object == "none") throw Error("sim.object is none: the gripper must hold an object to teach it");
    if (!cameraRate) sim.frame_rate_hz = sim::frameRateForSnapshots(sim, sim::kSnapshotsPerPath, rule.interval_frames);
    return sim;
}

}  // namespace heft::hw
