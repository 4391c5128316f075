#include "hw/sim/sim_session.h"

namespace heft::hw::sim {

double frameRateForSnapshots(const SimParams& sim, int snapshots, int interval) {
    double pathLength_m = 4.0 * loadScene(sim).pathSide;
    return double(snapshots) * interval * sim.arm_speed_mps / pathLength_m;
}

SessionSetup sessionSetupFor(SimRig& rig, const MotionCommand& motion, SessionKind kind,
                             std::shared_ptr<const ArmDatabase> arm) {
    SessionSetup setup;
    setup.kind = kind;
    setup.calibration = rig.calibration();
    setup.frameRate_hz = rig.frameRate_hz();
    setup.commandedSpeed_mps = motion.speed_mps;
    setup.workspace = rig.arm().limits().workspace_m;
    setup.worldFromCamera = heft::worldFromCamera(rig.leftCamera().R_cw, rig.leftCamera().t_cw);
    setup.armDatabase = std::move(arm);
    return setup;
}

RecordingMeta recordingMetaFor(const StereoSource& source, const SimRig* rig) {
    RecordingMeta meta;
    meta.description = source.description();
    meta.frameRate_hz = source.frameRate_hz();
    if (rig) {
        meta.R_cw = rig->leftCamera().R_cw, meta.t_cw = rig->leftCamera().t_cw;
        meta.armSpeed_mps = rig->defaultMotion().speed_mps;
        meta.workspace = rig->arm().limits().workspace_m;
    }
    return meta;
}

}  // namespace heft::hw::sim
