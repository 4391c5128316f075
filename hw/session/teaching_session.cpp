#include "hw/session/teaching_session.h"

#include "hw/background_recording.h"

#include "core/db/object_database.h"
#include "core/db/refine_stored.h"
#include "core/eval/scorer.h"
#include "core/teach/engine_runner.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/motions.h"
#include "hw/recording.h"
#include "hw/session/session_rig.h"
#include "hw/session/snapshot_plan.h"
#include "hw/sim/sim_rig.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <mutex>
#include <thread>

namespace heft::hw {

namespace {
constexpr const char* kRecordingPrefix = "recording:";
// Frames queued between the source and the engine: enough to hide the source's jitter, few
// enough that a stop takes effect within a few frames.
constexpr size_t kQueuedFrames = 4;
// A live (real-time) source: the frame in progress and at most this many waiting. More would only
// add latency: what the engine cannot take in time is dropped, oldest first.
constexpr size_t kLiveQueuedFrames = 2;

// The engine's view of a recording: calibration, frame rate, commanded speed, workspace, camera pose.
SessionSetup recordingSetup(const RecordingSource& rec, SessionKind kind, std::shared_ptr<const ArmDatabase> arm) {
    const RecordingMeta& m = rec.meta();
    SessionSetup setup;
    setup.kind = kind;
    setup.calibration = rec.calibration();
    setup.frameRate_hz = m.frameRate_hz;
    setup.commandedSpeed_mps = m.armSpeed_mps;
    setup.workspace = m.workspace;
    setup.worldFromCamera = worldFromCamera(m.R_cw, m.t_cw);
    setup.pairedAtMeasuredOffset = m.cameraArmOffset_s.has_value();
    setup.armDatabase = std::move(arm);
    return setup;
}
}  // namespace

std::string simSourceDescription(const sim::SimParams& sim) {
    return "sim (seed " + std::to_string(sim.seed) + ", object " + sim.object + " #" + std::to_string(sim.object_index) +
           (sim.textures.empty() ? std::string() : ", textures " + sim.textures) + ")";
}

TeachingSession::TeachingSession(const Settings& settings, TeachingRequest request)
    : settings_(settings), request_(std::move(request)) {
    settings_.validate();
    if (request_.kind != SessionKind::ArmTraining && request_.kind != SessionKind::ObjectTeaching)
        throw Error(std::string("a teaching session is arm training or object teaching, not ") + sessionKindName(request_.kind));
    if (request_.maxSnapshots < 0) throw Error("the number of snapshots must not be negative (0: the whole motion)");
    const std::string& source = request_.source;
    if (!request_.recordDir.empty()) {
        // Checked before anything moves: the simulator and recordings have their own recorders.
        if (!isLiveCamera(source))
            throw Error("--record " + request_.recordDir + " records a live session (a live camera and arm); --source " + source +
                        (source == "sim" ? " records with `heft sim-record`" : " is a recording already"));
        if (std::filesystem::exists(std::filesystem::path(request_.recordDir) / "frames.csv"))
            throw Error("--record " + request_.recordDir + ": already holds a recording; choose another folder");
    }
    if (source == "sim") {
        sim_ = sessionRig(request_.sim.value_or(settings_.sim), request_.kind, request_.nativeRate, settings_.snapshot);
        sim_.validate();
        rig_ = sim::makeSimRig(sim_, request_.textures);
        sourceDescription_ = simSourceDescription(sim_);
    } else if (source.rfind(kRecordingPrefix, 0) == 0) {
        std::string dir = source.substr(std::char_traits<char>::length(kRecordingPrefix));
        if (dir.empty()) throw Error("--source recording: needs a folder (recording:DIR)");
        recording_ = std::make_unique<RecordingSource>(dir);  // a bad folder fails before the database is touched
        sourceDescription_ = source;
    } else if (!isLiveCamera(source)) {
        throw Error("source " + source +
                    ": a teaching session needs the arm's states with its frames: 'sim', 'recording:DIR', or a live camera "
                    "(uvc:, stream:) with a live arm (--arm) and its hand-eye file (--hand-eye)");
    } else {
        // A live camera with a live arm: everything checked (hand-eye file, camera, arm) before the
        // database is touched. The motion's parameters are the rig's (sim.motion, speed, turns).
        sim_ = request_.sim.value_or(settings_.sim);
        LiveRigRequest live = request_.live;
        live.camera = source;
        live_ = std::make_unique<LiveRig>(live, settings_);
        sim_.frame_rate_hz = live_->camera().frameRate_hz();
        sourceDescription_ = live_->description();
    }
}

TeachingSession::~TeachingSession() = default;

// The settings, with the rig the request names in place of theirs (an experiment's object, the
// window's next grasp), so that `--params` from the stored session runs the same rig.
std::string TeachingSession::storedParameters() const {
    if (!request_.sim) return settings_.json();
    Settings stored;
    stored.registry().setFromJson(settings_.json(), "the session's settings");
    stored.sim = *request_.sim;
    return stored.json();
}

int TeachingSession::plannedSnapshots() const {
    // Going on along the motion, the whole path's plan counts the interrupted sessions' snapshots
    // too; a limit counts only this session's.
    if (request_.maxSnapshots > 0) return request_.maxSnapshots + (resume_ ? resume_->earlierSnapshots : 0);
    if (rig_) return plannedSimSnapshots(settings_.snapshot, sim_, request_.nativeRate && request_.source == "sim");
    if (live_) return plannedSimSnapshots(settings_.snapshot, sim_, true);  // the camera's own rate
    return sim::kSnapshotsPerPath;  // a recording: the paper's square
}

SessionOutcome TeachingSession::run(const SessionHooks& hooks) { return runFeed(hooks, {}, {}); }

namespace {

// The simulated motion the database's arm training ran (its stored sim.motion; "square" before
// there was a choice).
std::string armTrainingMotion(const db::ObjectDatabase& database) {
    const int64_t id = database.info().armSession;
    for (const auto& s : database.sessions(false)) {
        if (s.id != id) continue;
        nlohmann::json p = nlohmann::json::parse(s.parameters, nullptr, false);
        if (p.is_object() && p.contains("sim.motion") && p["sim.motion"].is_string()) return p["sim.motion"].get<std::string>();
    }
    return "square";
}

}  // namespace

void checkSessionDatabase(const TeachingRequest& request, const db::ObjectDatabase& database) {
    if (request.kind != SessionKind::ObjectTeaching) return;
    if (request.object.empty()) throw Error("name the object to teach");
    if (request.resume && request.replace) throw Error("resume adds to an object and replace re-teaches it: choose one");
    if (request.resume) {
        if (!database.object(request.object))
            throw Error(database.path() + " holds no object named '" + request.object + "' to resume");
        return;
    }
    if (database.taught(request.object) && !request.replace)
        throw Error(database.path() + " already holds an object named '" + request.object +
                    "' (choose another name, or re-teach it: heft teach --replace)");
}

void TeachingSession::checkDatabase(db::ObjectDatabase& database) const { checkSessionDatabase(request_, database); }

SessionOutcome TeachingSession::runInto(db::ObjectDatabase& database, const SessionHooks& hooks) {
    if (!rig_ && !recording_ && !live_) throw Error("a teaching session runs once");  // before a session row is written
    checkDatabase(database);
    auto say = [&](const std::string& line) {
        if (hooks.note) hooks.note(line);
        else if (hooks.progress) hooks.progress(line);
    };
    if (request_.kind == SessionKind::ObjectTeaching) {
        std::optional<ArmFeatures> features = database.armFeatures();
        if (!features)
            throw Error(database.path() + " holds no arm feature database: train the arm first (`heft train-arm --db " +
                        database.path() + "`)");
        ArmParams arm = settings_.arm;
        // The arm's shape check compares each snapshot with the training snapshot of the same
        // number, which shows the arm at the same pose only when both ran the same motion.
        if ((rig_ || live_) && arm.shape_radius_m > 0) {
            std::string trained = armTrainingMotion(database);
            if (trained != sim_.motion) {
                arm.shape_radius_m = 0;
                say("the arm was trained with the " + trained + " motion and this session runs " + sim_.motion +
                                   ": the arm's shape check (arm.shape_radius_m) is off for it; train the arm with the same motion to use it");
            }
        }
        request_.arm = std::make_shared<const ArmDatabase>(*features, arm);
        if (request_.resume) {
            if (rig_) {
                resume_ = resumePoint(database, request_.object, sim_, pathLength(rig_->defaultMotion()));
            } else {
                resume_ = ResumePoint{};
                resume_->says = live_ ? "a live session runs its motion again from its start" : "a recording replays from its start";
            }
            say("resuming '" + request_.object + "': " + resume_->says);
        }
    }
    int64_t session = database.beginSession(request_.kind,
                                            request_.kind == SessionKind::ObjectTeaching ? request_.object : std::string(),
                                            sourceDescription_, storedParameters());
    // A live session's source is only whole once it started (the measured camera-arm offset).
    SessionOutcome out = runFeed(hooks, [&](const Snapshot& s) { database.addSnapshot(session, s); },
                                 [&](const std::string& source) { database.describeSession(session, source); });
    out.sessionId = session;
    if (request_.kind == SessionKind::ArmTraining) {
        ArmFeatures arm = armFeaturesFrom(out.snapshots, out.source);
        if (arm.descriptors.empty())
            throw Error("the training session found no moving arm features; the arm database is unchanged");
        out.armFeatures = arm.descriptors.rows;
        database.endSession(session, out.frames, out.frameRate_hz, db::ObjectDatabase::OtherSessions::Keep);
    } else {
        // The new session replaces the object's earlier ones (replace, or sessions interrupted),
        // unless it resumes them.
        database.endSession(session, out.frames, out.frameRate_hz,
                            request_.resume ? db::ObjectDatabase::OtherSessions::Join : db::ObjectDatabase::OtherSessions::Replace);
        out.objectsInDatabase = database.objects().size();
        if (settings_.refine.enabled) {
            // Cross-object refinement over everything the database holds, this object included.
            if (auto refined = db::refineStoredObjects(database, settings_.refine)) out.refinement = refined->report;
        }
    }
    return out;
}

namespace {

std::string progressLine(const std::string& label, const FrameResult& r, size_t snapshots) {
    std::string line = (label.empty() ? std::string() : label + ": ") + "frame " + std::to_string(r.sessionFrame + 1) + ", " + std::to_string(r.stereoFeatures) +
                       " stereo features, " + std::to_string(r.liveTrajectories) + " trajectories, " +
                       std::to_string(snapshots) + " snapshots";
    if (r.snapshot)
        line += " (last: " + std::to_string(r.snapshot->count(FeatureLabel::Object)) + " object, " +
                std::to_string(r.snapshot->count(FeatureLabel::Arm)) + " arm)";
    return line;
}

// What the engine's results become, between the source's thread (frames queued) and the engine's
// (results): the outcome's snapshots, their ground-truth labels, the store, the observer's frames.
class FeedRecorder {
public:
    FeedRecorder(SessionOutcome& out, int maxSnapshots, bool scoreWithTruth, bool keepFrames,
                 const std::function<void(const Snapshot&)>& store)
        : out_(out), maxSnapshots_(maxSnapshots), score_(scoreWithTruth), keepFrames_(keepFrames), store_(store) {}

    // Source thread, before the frame is pushed.
    void queued(const StereoFrame& frame, const GroundTruth* truth) {
        std::lock_guard lock(mutex_);
        if (score_ && truth) truthOf_.emplace(frame.index, *truth);
        if (keepFrames_) frameOf_.emplace(frame.index, frame);  // images are shared, not copied
        deliveredBy_.emplace(frame.index, ++delivered_);
    }

    struct Recorded {
        std::optional<StereoFrame> frame;  // when kept
        size_t snapshots = 0;              // taken so far
        int64_t processed = 0;             // frames so far, this one included
        // Frames delivered before this one that were never processed: the queue is first in, first
        // out and drops its oldest, so processed + dropped is every frame delivered up to this one
        // (the runner's own count also has the later frames dropped while this one was worked on).
        int64_t dropped = 0;
    };

    // Engine thread: one result, with the frame it belongs to and the counts so far.
    Recorded record(const FrameResult& r) {
        std::lock_guard lock(mutex_);
        ++processed_;
        sum_.sift_ms += r.timings.sift_ms, sum_.match_ms += r.timings.match_ms, sum_.track_ms += r.timings.track_ms;
        sum_.snapshot_ms += r.timings.snapshot_ms, sum_.total_ms += r.timings.total_ms;
        if (r.snapshot && (maxSnapshots_ == 0 || taken_ < size_t(maxSnapshots_))) {
            ++taken_;
            out_.snapshots.push_back(*r.snapshot);
            if (store_ && sinkError_.empty()) {
                try {
                    store_(*r.snapshot);
                } catch (const std::exception& e) {
                    sinkError_ = e.what();
                }
            }
            if (score_) {
                // A source that gave ground truth for some frames and not for this one: say so,
                // rather than a bare "map::at".
                auto truth = truthOf_.find(r.frame);
                if (truth == truthOf_.end())
                    throw Error("frame " + std::to_string(r.frame) + " has no ground truth to score its snapshot with "
                                "(the source gave truth for earlier frames)");
                label(*r.snapshot, truth->second);
            }
        }
        truthOf_.erase(truthOf_.begin(), truthOf_.upper_bound(r.frame));
        std::optional<StereoFrame> frame;
        if (auto it = frameOf_.find(r.frame); it != frameOf_.end()) frame = std::move(it->second);
        frameOf_.erase(frameOf_.begin(), frameOf_.upper_bound(r.frame));
        int64_t deliveredUpToThis = processed_;
        if (auto it = deliveredBy_.find(r.frame); it != deliveredBy_.end()) deliveredUpToThis = it->second;
        deliveredBy_.erase(deliveredBy_.begin(), deliveredBy_.upper_bound(r.frame));
        return {std::move(frame), taken_, processed_, std::max<int64_t>(0, deliveredUpToThis - processed_)};
    }

    size_t taken() const {
        std::lock_guard lock(mutex_);
        return taken_;
    }
    std::string sinkError() const {
        std::lock_guard lock(mutex_);
        return sinkError_;
    }
    StageTimings meanTimings() const {
        std::lock_guard lock(mutex_);
        if (processed_ == 0) return {};
        double n = double(processed_);
        return {sum_.sift_ms / n, sum_.match_ms / n, sum_.track_ms / n, sum_.snapshot_ms / n, sum_.total_ms / n};
    }

private:
    // Evaluation only: each snapshot feature's true surface at its left keypoint.
    void label(const Snapshot& s, const GroundTruth& gt) {
        std::vector<cv::Point2f> pts;
        for (const auto& f : s.features) pts.push_back(f.feature.left.pt);
        out_.truth.push_back(eval::Scorer::classesAt(gt, out_.surfaces, pts));
        std::vector<uint16_t> ids;
        for (auto p : pts) ids.push_back(eval::Scorer::surfaceAt(gt, p));
        out_.truthSurface.push_back(std::move(ids));
    }

    SessionOutcome& out_;
    const int maxSnapshots_;
    const bool score_, keepFrames_;
    const std::function<void(const Snapshot&)>& store_;
    mutable std::mutex mutex_;
    std::map<int64_t, GroundTruth> truthOf_;  // frames queued but not yet processed
    std::map<int64_t, StereoFrame> frameOf_;
    std::map<int64_t, int64_t> deliveredBy_;  // frame index -> frames delivered up to it, while queued
    int64_t delivered_ = 0;
    StageTimings sum_;
    int64_t processed_ = 0;
    size_t taken_ = 0;
    std::string sinkError_;
};

}  // namespace

// After a stop: what the simulated arm itself reports (its state read again once stopped).
std::string TeachingSession::armStopReport() {
    if (live_) return live_->stopReport();
    if (!rig_) return {};
    sim::SimArm& arm = rig_->arm();
    arm.advanceTo(arm.time());
    const auto& p = arm.state().position_m;
    char where[96];
    std::snprintf(where, sizeof where, " at (%.3f, %.3f, %.3f) m", p.x(), p.y(), p.z());
    return arm.state().moving ? std::string("; the simulated arm still reports moving") : "; the simulated arm reports it stopped" + std::string(where);
}

// A live session's start: the gripper to the path's start, the camera-arm offset measured and
// said, then the motion commanded.
SessionSetup TeachingSession::startLiveMotion(const SessionHooks& hooks, MotionCommand& motion, std::optional<double>& offset) {
    motion = live_->teachingMotion(sim_);
    live_->approach(motion, hooks.stopRequested);
    ClockOffsetEstimate e = live_->measureOffset(motion.speed_mps, hooks.stopRequested);
    offset = e.offset_s;
    char line[200];
    std::snprintf(line, sizeof line, "camera-arm offset %.3f s (%d points tracked over %d frames, %.2f px RMS): each frame "
                  "is paired with the arm's state that much earlier", e.offset_s, e.points, e.frames, e.rms_px);
    if (hooks.note) hooks.note(line);
    else if (hooks.progress) hooks.progress(line);
    sourceDescription_ = live_->description();
    live_->arm().execute(motion);  // refused whole, before anything moves, when it breaks a limit
    return live_->setup(motion, request_.kind, request_.arm);
}

SessionOutcome TeachingSession::runFeed(const SessionHooks& hooks, const std::function<void(const Snapshot&)>& store,
                                        const std::function<void(const std::string&)>& described) {
    if (!rig_ && !recording_ && !live_) throw Error("a teaching session runs once");
    StereoSource& src = rig_ ? static_cast<StereoSource&>(*rig_) : live_ ? live_->camera() : *recording_;
    Arm* arm = rig_ ? static_cast<Arm*>(&rig_->arm()) : live_ ? &live_->arm() : nullptr;  // the one the session moves
    std::optional<double> offset;
    // The front end holds the live arm from here until this run ends, however it ends.
    struct ArmRelease {
        const SessionHooks& hooks;
        bool held;
        ~ArmRelease() {
            if (held && hooks.armReady) hooks.armReady(nullptr);
        }
    } release{hooks, live_ != nullptr};
    MotionCommand motion;
    SessionSetup setup;
    if (rig_) {
        motion = rig_->defaultMotion();
        if (resume_ && resume_->distance_m > 0) {
            // On from where the interrupted session stopped: the gripper there, as it stood.
            motion = motionFrom(motion, resume_->distance_m);
            rig_->arm().place(motion.waypoints_m.front(),
                              motion.orientations.empty() ? rig_->arm().trueOrientation() : motion.orientations.front());
        }
        rig_->arm().execute(motion);
        setup = sim::sessionSetupFor(*rig_, motion, request_.kind, request_.arm);
        if (resume_) setup.firstSnapshotNumber = resume_->nextSnapshot;
    } else if (live_) {
        if (hooks.armReady) hooks.armReady(&live_->arm());
        setup = startLiveMotion(hooks, motion, offset);
        if (described) described(sourceDescription_);
    } else {
        setup = recordingSetup(*recording_, request_.kind, request_.arm);
    }
    std::unique_ptr<BackgroundRecording> recording;
    if (!request_.recordDir.empty()) {
        // What the replay's engine needs to see the same session: the rectified geometry, the
        // camera's rate, the commanded speed, the workspace and where the camera stands.
        RecordingMeta meta;
        meta.description = sourceDescription_;
        meta.frameRate_hz = setup.frameRate_hz;
        const Eigen::Isometry3d cameraFromWorld = setup.worldFromCamera.value_or(Eigen::Isometry3d::Identity()).inverse();
        meta.R_cw = cameraFromWorld.linear(), meta.t_cw = cameraFromWorld.translation();
        meta.armSpeed_mps = setup.commandedSpeed_mps;
        meta.workspace = setup.workspace;
        meta.cameraArmOffset_s = offset;
        try {
            recording = std::make_unique<BackgroundRecording>(request_.recordDir, setup.calibration, meta);
        } catch (const Error&) {
            if (arm) arm->stop();  // the motion has started: a folder that cannot be written stops it
            throw;
        }
    }
    TeachingEngine engine(settings_.teach(), setup);
    const int planned = plannedSnapshots(), maxSnapshots = request_.maxSnapshots;

    SessionOutcome out;
    out.source = src.description();
    out.armSpeed_mps = engine.armSpeed_mps();
    out.cameraArmOffset_s = offset;
    out.frameRate_hz = setup.frameRate_hz;
    if (src.surfaces()) out.surfaces = *src.surfaces();
    const bool scoreWithTruth = request_.scoreWithTruth && (rig_ || (recording_ && recording_->hasGroundTruth()));
    FeedRecorder recorder(out, maxSnapshots, scoreWithTruth, hooks.onFrame || recording, store);
    auto listener = [&](std::shared_ptr<const FrameResult> r) {
        // Once a stop is asked for, what the engine still finishes (its queued frames) is not
        // recorded: the operator's stop is where the session ends, not a few snapshots later.
        if (hooks.stopRequested && hooks.stopRequested()) return;
        auto rec = recorder.record(*r);
        if (recording && rec.frame) recording->add(*rec.frame);  // the frames processed, in their order
        if (hooks.progress) hooks.progress(progressLine(request_.progressLabel, *r, rec.snapshots));
        if (hooks.onFrame && rec.frame)
            hooks.onFrame(SessionFrame{*rec.frame, *r, rec.snapshots, planned, rig_.get(), motion.speed_mps,
                                       rec.processed, rec.dropped, resume_ ? resume_->earlierSnapshots : 0});
    };
    const char* kept = store ? " (those stored stay stored; the session is marked incomplete)" : "";
    auto stopMessage = [&] {
        return "stopped after " + std::to_string(out.frames) + " frames and " + std::to_string(recorder.taken()) +
               " snapshots" + kept;
    };
    auto t0 = std::chrono::steady_clock::now();
    // At its native rate the simulated rig is a camera: each frame is delivered when its time
    // comes, whether or not the engine is ready (then the oldest waiting frame is dropped).
    const bool live = (request_.realTime && rig_) || live_;  // frames come at the camera's pace
    const bool paced = live_ != nullptr;                     // ... by the camera itself
    std::optional<double> firstFrame_s;
    {
        EngineRunner runner(engine, live ? kLiveQueuedFrames : kQueuedFrames, listener);
        try {
            bool first = true;
            auto enough = [&] { return maxSnapshots > 0 && recorder.taken() >= size_t(maxSnapshots); };
            // Enough frames for the snapshots asked for (a live source's dropped frames do not count:
            // there the snapshots taken decide).
            int64_t framesNeeded = maxSnapshots > 0 && !live ? int64_t(maxSnapshots) * std::max(settings_.snapshot.interval_frames, settings_.snapshot.turn_interval_frames) + 1 : 0;
            while ((first || !arm || arm->busy()) && !enough() && (framesNeeded == 0 || out.frames < framesNeeded)) {
                first = false;
                if (std::string e = recorder.sinkError(); !e.empty()) throw Error("storing a snapshot failed: " + e);
                if (hooks.stopRequested && hooks.stopRequested()) throw SessionStopped(stopMessage());
                if (hooks.paused && hooks.paused()) {
                    runner.pause();  // the queued frames wait too: nothing moves after the frame in progress
                    std::this_thread::sleep_for(std::chrono::milliseconds(20));
                    continue;
                }
                if (runner.paused()) runner.resume();
                if (live_ && !arm->connected())
                    throw Error(arm->name() + ": " + arm->fault() + "; the session stops");
                auto frame = src.next();
                if (!frame) {
                    if (arm) throw Error("the source ended before the arm finished its motion");
                    break;  // a recording ends where it ends
                }
                if (live_) {
                    // The arm's state the frame shows: at its capture time, less the measured offset.
                    const double clock = src.captureClock_s().value_or(NetworkArm::now());
                    frame->arm = live_->stateFor(clock);
                    // Its time is when the scene it shows was, on the arm drivers' clock: snapshots
                    // carry it, and an evaluation can ask a simulator's truth for that moment.
                    frame->time_s = clock - live_->offset_s().value_or(0.0);
                    if (!frame->arm) throw Error(arm->name() + " reported no state for the camera's frame " + std::to_string(frame->index));
                }
                recorder.queued(*frame, src.groundTruth());
                if (paced) {
                    if (!runner.pushDroppingOldest(std::move(*frame))) break;
                } else if (live) {
                    if (!firstFrame_s) firstFrame_s = frame->time_s;
                    std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                           std::chrono::duration<double>(frame->time_s - *firstFrame_s)));
                    if (!runner.pushDroppingOldest(std::move(*frame))) break;
                } else if (!runner.push(std::move(*frame))) {
                    break;  // the engine failed: wait() says why
                }
                ++out.frames;
            }
            // A stop that halted the arm directly (a front end's emergency stop) ends the motion
            // early: the session was stopped, not finished.
            if (hooks.stopRequested && hooks.stopRequested()) throw SessionStopped(stopMessage());
            // A live arm that stopped because its connection dropped or it faulted has not finished.
            if (live_ && (!arm->connected() || !arm->fault().empty()))
                throw Error(arm->name() + ": " + arm->fault() + "; the session stops");
        } catch (const SessionStopped&) {
            if (arm) arm->stop();  // the arm first, then the engine's queued frames
            runner.cancel();
            runner.wait();
            throw SessionStopped(stopMessage() + armStopReport());
        } catch (const Error& e) {
            if (arm) arm->stop();
            runner.cancel();
            runner.wait();
            throw Error(std::string(e.what()) + "; " + std::to_string(recorder.taken()) + " snapshots were taken" +
                        (store ? kept : " and discarded, nothing was stored"));
        }
        runner.finish();
        runner.wait();
        out.droppedFrames = runner.dropped();
        if (recording) out.framesRecorded = recording->finish();
        if (std::string e = recorder.sinkError(); !e.empty()) throw Error("storing a snapshot failed: " + e);
    }
    if (release.held && hooks.armReady) hooks.armReady(nullptr), release.held = false;  // before the arm goes
    rig_.reset(), recording_.reset(), live_.reset();  // one run per session
    if (maxSnapshots > 0 && out.snapshots.size() > size_t(maxSnapshots)) {
        out.snapshots.resize(size_t(maxSnapshots));
        if (!out.truth.empty()) out.truth.resize(size_t(maxSnapshots)), out.truthSurface.resize(size_t(maxSnapshots));
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.meanTimings = recorder.meanTimings();
    return out;
}

}  // namespace heft::hw
