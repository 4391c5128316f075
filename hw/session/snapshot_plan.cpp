#include "hw/session/snapshot_plan.h"

#include "hw/motions.h"
#include "hw/sim/sim_rig.h"
#include "hw/sim/sim_session.h"

#include <algorithm>
#include <cmath>

namespace heft::hw {

int plannedSnapshotInterval(const SnapshotParams& rule, const sim::SimParams& sim) {
    return sim.motion != "square" ? rule.turn_interval_frames : rule.interval_frames;
}

int plannedSimSnapshots(const SnapshotParams& rule, const sim::SimParams& sim, bool cameraRate) {
    const sim::SceneDescription scene = sim::loadScene(sim);
    const MotionCommand motion = teachingMotion(sim.motion, scene.pathCentre, scene.pathSide, sim.arm_speed_mps,
                                                {sim.turn_step_deg, sim.tilt_deg});
    const double squares = pathLength(motion) / (4.0 * scene.pathSide);
    const int interval = plannedSnapshotInterval(rule, sim);
    if (cameraRate) {
        // The inverse of frameRateForSnapshots: snapshots per square at the rig's own rate.
        const double unit = sim::frameRateForSnapshots(sim, 1, interval);
        if (unit > 0) return std::max(1, int(std::lround(squares * sim.frame_rate_hz / unit)));
    }
    const double faster = double(rule.interval_frames) / interval;
    return std::max(1, int(std::lround(squares * sim::kSnapshotsPerPath * faster)));
}

}  // namespace heft::hw
