#pragma once
// One teaching session on the simulated rig, run through the threaded engine: the rig renders and
// commands the arm on this thread, the engine runs on its own. Ground truth, when asked for, is
// read only here, by evaluation, for the frames that took a snapshot.
#include "core/eval/feature_counts.h"
#include "core/teach/teaching_engine.h"
#include "hw/settings.h"
#include "hw/sim/sim_session.h"
#include "hw/sim/texture_set.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace heft::hw { class RecordingSource; }

namespace heft::app {

struct SessionOutcome {
    std::vector<Snapshot> snapshots;
    std::vector<std::vector<SurfaceClass>> truth;  // per snapshot, per feature (when scored)
    std::vector<std::vector<uint16_t>> truthSurface;  // the surface ids behind `truth`
    std::vector<Surface> surfaces;
    int64_t frames = 0;
    double seconds = 0;
    double armSpeed_mps = 0, frameRate_hz = 0;
    StageTimings meanTimings;
    std::string source;
};

struct SessionRequest {
    SessionKind kind = SessionKind::ObjectTeaching;
    hw::sim::SimParams sim;                   // the rig for this session
    std::shared_ptr<const ArmDatabase> arm;   // object sessions
    int maxSnapshots = 0;                     // stop after this many snapshots (0: at the end of the path)
    bool nativeRate = false;                  // keep sim.frame_rate_hz instead of the paper's 18 per square
    bool scoreWithTruth = false;
    std::string progressLabel;
    std::shared_ptr<const hw::sim::TextureSet> textures;  // loaded once for many sessions (optional)
    // Called on the engine's thread with each snapshot as it is taken (to store it at once); an
    // exception it throws stops the session with its message.
    std::function<void(const Snapshot&)> onSnapshot;
};

using hw::sim::frameRateForSnapshots;
using hw::sim::kSnapshotsPerPath;

// An experiment's arm training: the motion with an empty gripper, no distractor and no marker
// (in Table 3 the marker is what the arm database has never seen).
SessionRequest armTrainingRequest(const hw::sim::SimParams& sim, int maxSnapshots, bool nativeRate,
                                  std::shared_ptr<const hw::sim::TextureSet> textures, std::string progressLabel);

// Runs the rig's default motion to its end. Throws heft::Error when the source fails, the
// snapshot sink fails, or the session is interrupted (SIGINT/SIGTERM); nothing is returned then
// (what onSnapshot stored stays stored).
SessionOutcome runSimSession(const hw::Settings& settings, const SessionRequest& request);

// The same session replayed from a Heft recording (hw/recording.h): its frames, timestamps and
// arm states, scored with its ground truth when it has some. Deterministic: the same recording
// gives the same snapshots and labels, and a recording of a simulated session gives what the live
// session gave.
SessionOutcome runRecordingSession(const hw::Settings& settings, const SessionRequest& request, const std::string& dir);
// The engine's view of a recording: calibration, frame rate, commanded speed, workspace, camera pose.
SessionSetup recordingSetup(const hw::RecordingSource& rec, SessionKind kind, std::shared_ptr<const ArmDatabase> arm);

// Installs SIGINT/SIGTERM handlers that cancel a running session cleanly.
void installInterruptHandler();
bool interrupted();

}  // namespace heft::app
