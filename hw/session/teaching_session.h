#pragma once
// One teaching session — arm training or object teaching — for every front end: `heft train-arm`,
// `heft teach`, `heft experiment` and the window all run this type. It owns the rules a session
// follows wherever it is started from:
// - arm training shows the arm alone: no held object, no distractor, no marker on the simulated
//   rig (in Table 3 the marker is what the arm database has never seen);
// - everything is validated (parameters, source, database preconditions) before anything is
//   written; a database session begins with the parameters it really runs with;
// - snapshots are stored as they are taken (one transaction each: a killed session keeps what it
//   committed), the session ends complete only when the motion finished, and refinement across
//   objects runs when refine.enabled.
// The source runs on the caller's thread, the engine on its own (core/teach/engine_runner.h).
#include "core/error.h"
#include "core/eval/feature_counts.h"
#include "core/teach/refiner.h"
#include "core/teach/teaching_engine.h"
#include "hw/session/live_rig.h"
#include "hw/session/resume_point.h"
#include "hw/settings.h"
#include "hw/sim/sim_session.h"
#include "hw/sim/texture_set.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace heft::db { class ObjectDatabase; }

namespace heft::hw {

class RecordingSource;

struct TeachingRequest {
    SessionKind kind = SessionKind::ObjectTeaching;
    std::string object;          // object teaching into a database: the object's name
    std::string source = "sim";  // "sim" (the simulated rig), "recording:DIR" (a recorded session), or a
                                 // live camera (uvc:, stream:, ...) with a live arm and a hand-eye file (`live`)
    LiveRigRequest live;         // a live camera's calibration, the arm, the hand-eye file (live.camera is `source`)
    std::string recordDir;       // a live session: the frames it processes recorded here (replaying the
                                 // folder gives the same snapshots); empty: none
    std::optional<sim::SimParams> sim;  // the rig, when not the settings' (experiments vary the object)
    int maxSnapshots = 0;        // stop after this many snapshots (0: at the end of the motion)
    bool nativeRate = false;     // keep sim.frame_rate_hz instead of the paper's 18 snapshots per square
    bool realTime = false;       // the rig delivers each frame when its time comes, as a camera does:
                                 // frames the engine cannot take in time are dropped, oldest first,
                                 // and counted (teach and train-arm at --native-rate; experiments
                                 // stay frame-exact and machine-independent)
    bool scoreWithTruth = false; // label each snapshot feature with the source's ground truth (evaluation)
    bool replace = false;        // runInto: re-teach an object the database already holds
    bool resume = false;         // runInto: add snapshots to an object the database holds (its
                                 // interrupted sessions join this one instead of being replaced)
    std::shared_ptr<const ArmDatabase> arm;  // run(): object sessions (runInto reads the database's)
    std::shared_ptr<const sim::TextureSet> textures;  // loaded once for many sessions (optional)
    std::string progressLabel;   // the start of each progress line
};

// One processed frame, as an observer sees it (on the engine's thread).
struct SessionFrame {
    const StereoFrame& frame;         // its images and arm state
    const FrameResult& result;        // features, trajectories, the snapshot when one was taken
    size_t snapshots = 0;             // taken so far
    int plannedSnapshots = 0;
    const sim::SimRig* rig = nullptr; // the simulated rig, when that is the source
    double commandedSpeed_mps = 0;
    int64_t processedFrames = 0;      // so far, this one included
    int64_t droppedFrames = 0;        // delivered before this one, never processed (live sources): with
                                      // processedFrames, every frame delivered up to this one
    int earlierSnapshots = 0;         // resumed: the interrupted sessions' (the object's total is both)
};

struct SessionHooks {
    std::function<void(const SessionFrame&)> onFrame;  // engine thread; must not block for long
    std::function<void(const std::string&)> progress;  // one line per frame
    // What the session says once (where a resumed session goes on, a check it turns off); without
    // it, those lines go to progress.
    std::function<void(const std::string&)> note;
    // Polled between frames (the session stops: SessionStopped) and, on the engine's thread, before
    // each result is recorded (nothing is stored after a stop): must be safe from any thread.
    std::function<bool()> stopRequested;
    std::function<bool()> paused;         // while true no frames are taken (the simulated arm holds too)
    // A live session's arm once it is connected, and nullptr when the session lets it go: a front
    // end's emergency stop stops it directly (Arm::stop is safe from any thread).
    std::function<void(Arm*)> armReady;
};

// A session stopped on request; what was stored stays stored, marked incomplete.
struct SessionStopped : Error {
    using Error::Error;
};

struct SessionOutcome {
    std::vector<Snapshot> snapshots;
    std::vector<std::vector<SurfaceClass>> truth;      // per snapshot, per feature (when scored)
    std::vector<std::vector<uint16_t>> truthSurface;   // the surface ids behind `truth`
    std::vector<Surface> surfaces;
    int64_t frames = 0;         // delivered by the source
    int64_t droppedFrames = 0;  // of those, dropped unprocessed (a live source the engine fell behind)
    double seconds = 0;
    double armSpeed_mps = 0, frameRate_hz = 0;
    StageTimings meanTimings;
    std::string source;
    // runInto only:
    std::optional<double> cameraArmOffset_s;  // live: measured at the start, used to pair frames with the arm
    int64_t framesRecorded = 0;                // live with recordDir: the frames written there
    int64_t sessionId = 0;
    int armFeatures = 0;                       // arm training: features of the new arm database
    std::optional<RefineReport> refinement;    // object teaching with refine.enabled
    size_t objectsInDatabase = 0;
};

class TeachingSession {
public:
    // Checks the settings, the request and the source (a recording's folder opens, the rig's
    // scene loads); throws heft::Error naming what is wrong, before anything is written.
    TeachingSession(const Settings& settings, TeachingRequest request);
    ~TeachingSession();
    TeachingSession(const TeachingSession&) = delete;
    TeachingSession& operator=(const TeachingSession&) = delete;

    // Runs to the end of the motion (or maxSnapshots) and returns the snapshots (experiments).
    // Throws SessionStopped when stopped, heft::Error when the source or the engine fails.
    SessionOutcome run(const SessionHooks& hooks = {});
    // The same, stored into `database` as it runs (see the header comment). An object session
    // needs the database's arm feature database; a taught object needs request.replace.
    SessionOutcome runInto(db::ObjectDatabase& database, const SessionHooks& hooks = {});

    const TeachingRequest& request() const { return request_; }
    // The source as the session records it ("sim (seed 1, object cube #0)", a recording's folder).
    const std::string& sourceDescription() const { return sourceDescription_; }
    // The object's snapshots when the session ends: the whole motion's (resumed: with those of the
    // sessions it goes on from) or maxSnapshots more.
    int plannedSnapshots() const;
    // A resumed session, once runInto has read the database: where along the motion it goes on
    // (hw/session/resume_point.h); also said through hooks.progress.
    const std::optional<ResumePoint>& resumedFrom() const { return resume_; }
    // The simulated rig's parameters this session runs with (arm training: the arm alone).
    const sim::SimParams& simParams() const { return sim_; }

private:
    // `store` takes each snapshot, `described` the source's description once a live rig started.
    SessionOutcome runFeed(const SessionHooks& hooks, const std::function<void(const Snapshot&)>& store,
                           const std::function<void(const std::string&)>& described);
    SessionSetup startLiveMotion(const SessionHooks& hooks, MotionCommand& motion, std::optional<double>& offset);
    void checkDatabase(db::ObjectDatabase& database) const;
    std::string armStopReport();
    std::string storedParameters() const;  // what the database records the session ran with

    const Settings& settings_;
    TeachingRequest request_;
    sim::SimParams sim_;  // the rig's parameters for this session (arm training: the arm alone)
    std::unique_ptr<sim::SimRig> rig_;
    std::unique_ptr<RecordingSource> recording_;
    std::unique_ptr<LiveRig> live_;
    std::string sourceDescription_;
    std::optional<ResumePoint> resume_;
};

// The database's preconditions for an object session, before anything starts: a name, resume and
// replace not both, the object there to resume, a taught name only with replace (heft::Error
// saying which). Every front end asks this one definition; runInto asks it again.
void checkSessionDatabase(const TeachingRequest& request, const db::ObjectDatabase& database);

// The source description of a session on the simulated rig with these parameters.
std::string simSourceDescription(const sim::SimParams& sim);

}  // namespace heft::hw
