#include "app/teach_session.h"

#include "app/common.h"
#include "core/error.h"
#include "core/eval/scorer.h"
#include "core/teach/engine_runner.h"
#include "hw/recording.h"
#include "hw/sim/sim_rig.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <map>
#include <mutex>

namespace heft::app {

namespace {
std::atomic<bool> gInterrupted{false};
extern "C" void onSignal(int) { gInterrupted = true; }
}  // namespace

void installInterruptHandler() {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
}

bool interrupted() { return gInterrupted.load(); }

SessionRequest armTrainingRequest(const hw::sim::SimParams& sim, int maxSnapshots, bool nativeRate,
                                  std::shared_ptr<const hw::sim::TextureSet> textures, std::string progressLabel) {
    SessionRequest req;
    req.kind = SessionKind::ArmTraining;
    req.sim = sim;
    req.sim.object = "none", req.sim.distractor = false, req.sim.marker = false;
    req.maxSnapshots = maxSnapshots, req.nativeRate = nativeRate, req.textures = std::move(textures);
    req.progressLabel = std::move(progressLabel);
    return req;
}

namespace {

// The frames of one session and what the engine must know of them.
struct SessionFeed {
    hw::StereoSource* source = nullptr;
    SessionSetup setup;
    std::function<bool()> armBusy;  // the simulated rig: the session lasts while the arm moves
};

SessionOutcome runFeed(const hw::Settings& settings, const SessionRequest& req, SessionFeed& feed);

}  // namespace

SessionOutcome runSimSession(const hw::Settings& settings, const SessionRequest& req) {
    hw::sim::SimParams simParams = req.sim;
    if (!req.nativeRate)
        simParams.frame_rate_hz = frameRateForSnapshots(simParams, kSnapshotsPerPath, settings.snapshot.interval_frames);
    auto rig = hw::sim::makeSimRig(simParams, req.textures);
    hw::MotionCommand motion = rig->defaultMotion();
    rig->arm().execute(motion);
    SessionFeed feed;
    feed.source = rig.get();
    feed.setup = hw::sim::sessionSetupFor(*rig, motion, req.kind, req.arm);
    feed.armBusy = [r = rig.get()] { return r->arm().busy(); };
    return runFeed(settings, req, feed);
}

SessionOutcome runRecordingSession(const hw::Settings& settings, const SessionRequest& req, const std::string& dir) {
    hw::RecordingSource rec(dir);
    SessionFeed feed;
    feed.source = &rec;
    feed.setup = recordingSetup(rec, req.kind, req.arm);
    SessionRequest r = req;
    r.scoreWithTruth = req.scoreWithTruth && rec.hasGroundTruth();
    return runFeed(settings, r, feed);
}

SessionSetup recordingSetup(const hw::RecordingSource& rec, SessionKind kind, std::shared_ptr<const ArmDatabase> arm) {
    const hw::RecordingMeta& m = rec.meta();
    SessionSetup setup;
    setup.kind = kind;
    setup.calibration = rec.calibration();
    setup.frameRate_hz = m.frameRate_hz;
    setup.commandedSpeed_mps = m.armSpeed_mps;
    setup.workspace = m.workspace;
    setup.worldFromCamera = worldFromCamera(m.R_cw, m.t_cw);
    setup.armDatabase = std::move(arm);
    return setup;
}

namespace {

SessionOutcome runFeed(const hw::Settings& settings, const SessionRequest& req, SessionFeed& feed) {
    hw::StereoSource& src = *feed.source;
    TeachingEngine engine(settings.teach(), feed.setup);
    const SessionSetup& setup = feed.setup;

    SessionOutcome out;
    out.source = src.description();
    out.armSpeed_mps = engine.armSpeed_mps();
    out.frameRate_hz = setup.frameRate_hz;
    std::mutex mutex;
    std::map<int64_t, GroundTruth> truthOf;  // frames queued but not yet processed
    std::vector<Surface> surfaces = src.surfaces() ? *src.surfaces() : std::vector<Surface>{};
    out.surfaces = surfaces;
    StageTimings sum;
    int64_t processed = 0;
    std::atomic<size_t> snapshotsTaken{0};
    std::string sinkError;  // guarded by mutex
    auto listener = [&](std::shared_ptr<const FrameResult> r) {
        std::lock_guard lock(mutex);
        ++processed;
        sum.sift_ms += r->timings.sift_ms, sum.match_ms += r->timings.match_ms, sum.track_ms += r->timings.track_ms;
        sum.snapshot_ms += r->timings.snapshot_ms, sum.total_ms += r->timings.total_ms;
        if (r->snapshot && (req.maxSnapshots == 0 || snapshotsTaken < size_t(req.maxSnapshots))) {
            ++snapshotsTaken;
            out.snapshots.push_back(*r->snapshot);
            if (req.onSnapshot && sinkError.empty()) {
                try {
                    req.onSnapshot(*r->snapshot);
                } catch (const std::exception& e) {
                    sinkError = e.what();
                }
            }
            if (req.scoreWithTruth) {
                std::vector<cv::Point2f> pts;
                for (const auto& f : r->snapshot->features) pts.push_back(f.feature.left.pt);
                const GroundTruth& gt = truthOf.at(r->frame);
                out.truth.push_back(eval::Scorer::classesAt(gt, surfaces, pts));
                std::vector<uint16_t> ids;
                for (auto p : pts) ids.push_back(eval::Scorer::surfaceAt(gt, p));
                out.truthSurface.push_back(std::move(ids));
            }
        }
        truthOf.erase(truthOf.begin(), truthOf.upper_bound(r->frame));
        std::string line = req.progressLabel + ": frame " + std::to_string(r->sessionFrame + 1) + ", " +
                           std::to_string(r->stereoFeatures) + " stereo features, " +
                           std::to_string(r->liveTrajectories) + " trajectories, " +
                           std::to_string(out.snapshots.size()) + " snapshots";
        if (r->snapshot)
            line += " (last: " + std::to_string(r->snapshot->count(FeatureLabel::Object)) + " object, " +
                    std::to_string(r->snapshot->count(FeatureLabel::Arm)) + " arm)";
        progress(line);
    };

    auto t0 = std::chrono::steady_clock::now();
    {
        EngineRunner runner(engine, 4, listener);
        try {
            bool first = true;
            auto enough = [&] { return req.maxSnapshots > 0 && snapshotsTaken >= size_t(req.maxSnapshots); };
            int64_t framesNeeded = req.maxSnapshots > 0 ? int64_t(req.maxSnapshots) * settings.snapshot.interval_frames + 1 : 0;
            while ((first || !feed.armBusy || feed.armBusy()) && !enough() &&
                   (framesNeeded == 0 || out.frames < framesNeeded)) {
                first = false;
                {
                    std::lock_guard lock(mutex);
                    if (!sinkError.empty()) throw Error("storing a snapshot failed: " + sinkError);
                }
                if (interrupted()) {
                    runner.cancel();
                    progressDone();
                    throw Error("interrupted after " + std::to_string(out.frames) + " frames: the session was cancelled");
                }
                auto frame = src.next();
                if (!frame) {
                    if (feed.armBusy) throw Error("the source ended before the arm finished its motion");
                    break;  // a recording ends where it ends
                }
                if (req.scoreWithTruth) {
                    std::lock_guard lock(mutex);
                    truthOf.emplace(frame->index, *src.groundTruth());
                }
                if (!runner.push(std::move(*frame))) break;  // the engine failed: wait() says why
                ++out.frames;
            }
        } catch (const Error& e) {
            runner.cancel();
            runner.wait();
            progressDone();
            throw Error(std::string(e.what()) + "; " + std::to_string(out.snapshots.size()) + " snapshots were taken" +
                        (req.onSnapshot ? " (those stored stay stored; the session is marked incomplete)"
                                        : " and discarded, nothing was stored"));
        }
        runner.finish();
        runner.wait();
        if (!sinkError.empty()) {
            progressDone();
            throw Error("storing a snapshot failed: " + sinkError);
        }
    }
    progressDone();
    if (req.maxSnapshots > 0 && out.snapshots.size() > size_t(req.maxSnapshots)) {
        out.snapshots.resize(size_t(req.maxSnapshots));
        if (!out.truth.empty()) out.truth.resize(size_t(req.maxSnapshots)), out.truthSurface.resize(size_t(req.maxSnapshots));
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (processed > 0) {
        double n = double(processed);
        out.meanTimings = {sum.sift_ms / n, sum.match_ms / n, sum.track_ms / n, sum.snapshot_ms / n, sum.total_ms / n};
    }
    return out;
}

}  // namespace

}  // namespace heft::app
