#pragma once
// Where a resumed teaching session on the simulated rig goes on: the object's interrupted
// sessions (those after its last complete one) ran the motion from its start, each one on from
// where the one before stopped; the next goes on from the last one's last snapshot, numbering its
// snapshots on from there. When that cannot be known (another motion, nothing interrupted, the
// end already reached) it restarts the motion, and says why.
#include "hw/sim/sim_params.h"

#include <string>

namespace heft::db { class ObjectDatabase; }

namespace heft::hw {

struct ResumePoint {
    double distance_m = 0;   // along the motion's path; 0: from its start
    int nextSnapshot = 0;    // the number the session's first snapshot takes
    int earlierSnapshots = 0;  // going on: the interrupted sessions' snapshots (the progress counts them too)
    std::string says;        // for the operator: continues from where, or restarts and why
};

// `pathLength_m`: of the motion the session will run (sim.motion on this rig).
ResumePoint resumePoint(const db::ObjectDatabase& database, const std::string& object, const sim::SimParams& sim,
                        double pathLength_m);

}  // namespace heft::hw
