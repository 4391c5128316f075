#include "ui/live_engine.h"

#include "hw/arm.h"

#include "core/calib/hand_eye_file.h"
#include "core/error.h"
#include "core/stereo_matcher.h"
#include "hw/settings.h"
#include "hw/sim/sim_rig.h"
#include "core/db/object_database.h"
#include "core/recog/stereo_scene.h"
#include "hw/recording.h"
#include "hw/session/frame_loop.h"
#include "hw/session/next_grasp.h"
#include "hw/session/teaching_session.h"
#include "hw/sim/sim_session.h"
#include "hw/source_spec.h"
#include "hw/sources/uvc_stereo_source.h"
#include "ui/image_convert.h"

#include <array>
#include <cmath>
#include <map>

namespace heft::ui {

LiveEngine::LiveEngine(const hw::Settings& settings, QObject* parent) : QObject(parent), settings_(settings) {
    qRegisterMetaType<LiveFramePtr>();
}

LiveEngine::~LiveEngine() { stop(); }

void LiveEngine::setSource(const QString& spec, const QString& calib) {
    sourceSpec_ = spec.trimmed().isEmpty() ? QString("sim") : spec.trimmed();
    sourceCalib_ = calib;
}

void LiveEngine::setRecording(const QString& dir) {
    std::lock_guard lock(mutex_);
    recordDir_ = dir;
}

void LiveEngine::setCameraControls(double exposure, double gain) {
    exposure_ = exposure;
    gain_ = gain;
}

void LiveEngine::describeSource(LiveFrame& out, const hw::StereoSource& src, const StereoFrame& frame) {
    out.source = QString::fromStdString(src.description());
    const auto& c = src.calibration();
    out.resolution = QSize(frame.left.cols, frame.left.rows);
    out.frameRate_hz = src.frameRate_hz(), out.focal_px = c.fx(), out.baseline_m = c.baseline_m();
    out.rectified = !c.needsRemap();
    out.hasArm = frame.arm.has_value();
    if (frame.arm) {
        const auto& p = frame.arm->position_m;
        out.gripper_m = QVector3D(float(p.x()), float(p.y()), float(p.z()));
        out.armMoving = frame.arm->moving;
    }
    if (auto* uvc = dynamic_cast<const hw::UvcStereoSource*>(&src)) {
        out.pairingError_ms = uvc->sideBySide() ? -1 : uvc->lastPairingError_s() * 1000;
        out.cameraFps = uvc->measuredFps();
        out.cameraState = uvc->state() == hw::UvcState::Streaming ? tr("streaming") : tr("reconnecting");
    }
}

void LiveEngine::start(const QString& recognitionDatabase) {
    if (running_) return;
    if (thread_.joinable()) thread_.join();  // a session that ended by itself
    running_ = true;
    thread_ = std::thread([this, recognitionDatabase] { loop(recognitionDatabase); });
}

void LiveEngine::startSession(const SessionPlan& plan) {
    if (running_) return;
    if (thread_.joinable()) thread_.join();  // a session that ended by itself
    running_ = true;
    thread_ = std::thread([this, plan] { sessionLoop(plan); });
}

void LiveEngine::publish(std::shared_ptr<LiveFrame> out) {
    bool wasEmpty;
    {
        std::lock_guard lock(mutex_);
        wasEmpty = !pending_;
        pending_ = std::move(out);
    }
    ++processed_;
    if (wasEmpty) emit frameAvailable();
}

// Reads only what does not change during a session (the rig runs on another thread) and the frame.
void LiveEngine::describeRig(LiveFrame& out, const hw::sim::SimRig& rig, const StereoFrame& frame, double speed_mps) {
    out.source = QString::fromStdString(rig.description());
    const auto& c = rig.calibration();
    out.resolution = QSize(c.imageSize().width, c.imageSize().height);
    out.frameRate_hz = rig.frameRate_hz(), out.focal_px = c.fx(), out.baseline_m = c.baseline_m();
    out.rectified = !c.needsRemap();
    const auto& limits = rig.arm().limits();
    auto q = [](const Eigen::Vector3d& v) { return QVector3D(float(v.x()), float(v.y()), float(v.z())); };
    out.workspaceMin_m = q(limits.workspace_m.min()), out.workspaceMax_m = q(limits.workspace_m.max());
    out.maxSpeed_mps = limits.maxSpeed_mps, out.commandedSpeed_mps = speed_mps;
    out.pathSide_m = rig.scene().pathSide;
    const auto& cam = rig.leftCamera();
    auto toCamera = [&](const Eigen::Vector3d& w) { return Eigen::Vector3d(cam.R_cw * w + cam.t_cw); };
    auto project = [&](const Eigen::Vector3d& p) {
        return QPointF(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy);
    };
    // The workspace box: its corners in the camera frame, its edges in the image (all in front).
    const auto& box = limits.workspace_m;
    std::array<Eigen::Vector3d, 8> corners;
    for (int i = 0; i < 8; ++i) {
        Eigen::Vector3d w((i & 1 ? box.max() : box.min()).x(), (i & 2 ? box.max() : box.min()).y(),
                          (i & 4 ? box.max() : box.min()).z());
        corners[size_t(i)] = toCamera(w);
        out.workspaceCorners_m.push_back(q(corners[size_t(i)]));
    }
    for (int i = 0; i < 8; ++i)
        for (int axis : {1, 2, 4})
            if (!(i & axis) && corners[size_t(i)].z() > 0.05 && corners[size_t(i | axis)].z() > 0.05)
                out.workspaceEdges.push_back(QLineF(project(corners[size_t(i)]), project(corners[size_t(i | axis)])));
    if (frame.arm) {
        out.gripper_m = q(frame.arm->position_m);
        Eigen::Vector3d rpy = frame.arm->orientation.toRotationMatrix().eulerAngles(0, 1, 2) * (180.0 / M_PI);
        out.gripperRpy_deg = q(rpy);
        out.armMoving = frame.arm->moving;
        Eigen::Vector3d p = toCamera(frame.arm->position_m);
        out.gripperCamera_m = q(p);
        out.gripperImage = project(p);
    }
}

namespace {

// The window's plan as the session's request (hw/session/teaching_session.h).
hw::TeachingRequest requestOf(const SessionPlan& plan, const QString& title, const hw::Settings& settings) {
    hw::TeachingRequest req;
    req.kind = plan.armTraining ? SessionKind::ArmTraining : SessionKind::ObjectTeaching;
    req.object = plan.object.toStdString();
    req.maxSnapshots = plan.maxSnapshots;
    req.resume = plan.resume;
    req.nativeRate = req.realTime = plan.cameraRate;
    req.progressLabel = title.toStdString();
    if (plan.grasp) {
        req.sim = settings.sim;
        req.sim->grasp_yaw_deg = plan.grasp->yaw_deg, req.sim->grasp_pitch_deg = plan.grasp->pitch_deg;
        req.sim->validate();
    }
    if (!plan.source.isEmpty()) {
        req.source = plan.source.toStdString();
        req.live.calib = plan.calib.toStdString();
        req.live.arm = plan.arm.toStdString();
        req.live.handEye = plan.handEye.toStdString();
    }
    return req;
}

}  // namespace

// What the session's snapshots said so far: each trajectory's verdict (its trail's colour and
// why), and the features stored by label.
struct LiveEngine::SessionTally {
    struct Verdict {
        int label;
        QString why;
    };
    std::map<int64_t, Verdict> labelOf;
    int object = 0, arm = 0, rejected = 0;
};

std::shared_ptr<LiveFrame> LiveEngine::liveFrameOf(const hw::SessionFrame& f, const QString& title, SessionTally& tally) {
    const FrameResult& r = f.result;
    auto out = std::make_shared<LiveFrame>();
    out->index = f.frame.index, out->time_s = f.frame.time_s, out->session = title;
    out->left = toQImage(f.frame.left), out->right = toQImage(f.frame.right);
    out->leftSift = int(r.leftFeatures), out->rightSift = int(r.rightFeatures);
    out->stereoFeatures = int(r.stereoFeatures);
    out->siftMs = r.timings.sift_ms, out->matchMs = r.timings.match_ms;
    out->trackMs = r.timings.track_ms, out->snapshotMs = r.timings.snapshot_ms;
    out->totalMs = r.timings.total_ms;
    if (r.snapshot) {
        for (const auto& sf : r.snapshot->features) {
            tally.labelOf[sf.trajectoryId] = {int(sf.label), QString::fromStdString(labelReason(sf))};
            const auto& p = sf.feature.position_m;
            out->snapshot.push_back({QPointF(sf.feature.left.pt.x, sf.feature.left.pt.y),
                                     QVector3D(float(p.x()), float(p.y()), float(p.z())), int(sf.label)});
            if (sf.label == FeatureLabel::Object) ++tally.object;
            else if (sf.label == FeatureLabel::Arm) ++tally.arm;
            else ++tally.rejected;
        }
    }
    for (const auto& tv : r.tracks) {
        LiveTrack lt;
        lt.id = tv.id, lt.head = QPointF(tv.pt.x, tv.pt.y), lt.length = tv.length;
        lt.head_m = QVector3D(tv.head_m.x(), tv.head_m.y(), tv.head_m.z());
        for (const auto& q : tv.trail) lt.trail.push_back(QPointF(q.x, q.y));
        for (const auto& q : tv.trail_m) lt.trail_m.push_back(QVector3D(q.x(), q.y(), q.z()));
        auto it = tally.labelOf.find(tv.id);
        if (it != tally.labelOf.end()) lt.label = it->second.label, lt.why = it->second.why;
        out->tracks.push_back(std::move(lt));
    }
    out->snapshots = f.earlierSnapshots + int(f.snapshots), out->plannedSnapshots = f.plannedSnapshots;  // the object's total
    out->processedFrames = f.processedFrames, out->droppedFrames = f.droppedFrames;
    if (r.regions) {
        auto rect = [](const cv::Rect& q) { return QRect(q.x, q.y, q.width, q.height); };
        out->siftRegionLeft = rect(r.regions->left), out->siftRegionRight = rect(r.regions->right);
    }
    out->objectFeatures = tally.object, out->armFeatures = tally.arm, out->rejectedFeatures = tally.rejected;
    if (f.rig) describeRig(*out, *f.rig, f.frame, f.commandedSpeed_mps);
    return out;
}

void LiveEngine::sessionLoop(SessionPlan plan) {
    // The session is hw/session/teaching_session.h, the one `heft teach` runs: this only maps its
    // frames to the live view.
    QString title = plan.armTraining ? tr("arm training") : (plan.resume ? tr("resuming %1") : tr("teaching %1")).arg(plan.object);
    try {
        hw::TeachingSession session(settings_, requestOf(plan, title, settings_));
        db::ObjectDatabase database(plan.database.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        SessionTally tally;
        hw::SessionHooks hooks;
        hooks.stopRequested = [this] { return !running_; };
        hooks.paused = [this] { return paused_.load(); };
        hooks.note = [this](const std::string& line) { emit sessionNote(QString::fromStdString(line)); };
        hooks.armReady = [this](hw::Arm* arm) {
            std::lock_guard lock(liveArmMutex_);
            liveArm_ = arm;
        };
        hooks.onFrame = [&](const hw::SessionFrame& f) { publish(liveFrameOf(f, title, tally)); };
        hw::SessionOutcome run = session.runInto(database, hooks);
        if (plan.grasp) {
            const std::string note = hw::graspsNote(database, plan.object.toStdString(), settings_.recog);
            emit sessionNote(note.empty() ? tr("its model: one grasp") : tr("its model: %1").arg(QString::fromStdString(note)));
        }
        if (!plan.armTraining) emit objectStored(plan.object);
        emit sessionFinished(tr("%1: %2 snapshots, %3 object, %4 arm, %5 rejected features stored in %6")
                                 .arg(title)
                                 .arg(run.snapshots.size())
                                 .arg(tally.object)
                                 .arg(tally.arm)
                                 .arg(tally.rejected)
                                 .arg(plan.database));
    } catch (const hw::SessionStopped& e) {
        emit sessionFinished(tr("%1 %2").arg(title, QString::fromStdString(e.what())));
    } catch (const std::exception& e) {
        emit failed(QString::fromStdString(e.what()));
    }
    running_ = false;
}

bool LiveEngine::waitWhilePaused() {
    if (!paused_) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return true;
}

void LiveEngine::stop() {
    requestStop();
    if (thread_.joinable()) thread_.join();
}

void LiveEngine::requestStop() {
    running_ = false;
    paused_ = false;
    // A live arm is stopped now, not when the session next looks between two frames.
    std::lock_guard lock(liveArmMutex_);
    if (liveArm_) liveArm_->stop();
}

LiveFramePtr LiveEngine::take() {
    std::lock_guard lock(mutex_);
    return std::exchange(pending_, nullptr);
}

namespace {

// A detection as the window shows it: its inliers in the left image, its position in the camera's
// frame and, when known, the arm's base frame (and an arm-taught model's own frame there).
LiveDetection liveDetection(const Detection& d, const SceneFeatures& scene, const std::optional<Eigen::Isometry3d>& baseFromCamera,
                            const Recognizer& rec) {
    LiveDetection ld;
    ld.object = QString::fromStdString(d.object), ld.matches = d.matches, ld.inliers = d.inliers;
    for (int i : d.inlierFeatures) ld.inliers_px.push_back(QPointF(scene.points[size_t(i)].x, scene.points[size_t(i)].y));
    if (d.position_m) {
        ld.position_m = QVector3D(float(d.position_m->x()), float(d.position_m->y()), float(d.position_m->z()));
        if (baseFromCamera) {
            const Eigen::Vector3d b = *baseFromCamera * *d.position_m;
            ld.inBase = true, ld.positionBase_m = QVector3D(float(b.x()), float(b.y()), float(b.z()));
            if (d.pose && rec.features().cameraFromGripperOf.count(d.view)) {
                const Eigen::Isometry3d object = *baseFromCamera * *d.pose;
                const Eigen::Vector3d o = object.translation(), x = object.linear().col(0);
                ld.objectPose = true, ld.objectOriginBase_m = QVector3D(float(o.x()), float(o.y()), float(o.z()));
                ld.objectYawBase_deg = std::atan2(x.y(), x.x()) * 180.0 / M_PI;
            }
        }
    }
    if (d.pose) {
        Eigen::AngleAxisd r(d.pose->rotation());
        ld.rotationAxis = QVector3D(float(r.axis().x()), float(r.axis().y()), float(r.axis().z()));
        ld.rotation_deg = r.angle() * 180.0 / M_PI;
    }
    return ld;
}

// The frame's images, SIFT counts, timings and stereo features, as the view shows them.
void describeFrame(LiveFrame& out, const StereoFrame& frame, const StereoFeatureSet& set) {
    out.index = frame.index;
    out.time_s = frame.time_s;
    out.left = toQImage(frame.left);
    out.right = toQImage(frame.right);
    out.leftSift = int(set.leftCount);
    out.rightSift = int(set.rightCount);
    out.stereoFeatures = int(set.features.size());
    out.siftMs = set.sift_ms;
    out.matchMs = set.match_ms;
    out.totalMs = set.sift_ms + set.match_ms;
    for (const auto& f : set.features)
        out.features.push_back({QPointF(f.left.pt.x, f.left.pt.y), QPointF(f.xRight, f.right.pt.y), float(f.position_m.z()),
                                QVector3D(float(f.position_m.x()), float(f.position_m.y()), float(f.position_m.z()))});
}

// Where detections go in the arm's base frame: the rig's own camera pose, or the hand-eye file of
// a live camera (refused, with the reason in `note`, when it was made for another camera).
std::optional<Eigen::Isometry3d> baseFrameOf(const hw::sim::SimRig* rig, const hw::StereoSource& src, const QString& handEye,
                                             const QString& sourceSpec, QString& note) {
    if (rig) return rig->baseFromCamera();
    if (handEye.isEmpty() || !hw::isLiveCamera(sourceSpec.toStdString())) return std::nullopt;
    try {
        HandEyeFile f = loadHandEye(handEye.toStdString());
        if (std::string why = handEyeCameraMismatch(f, src.calibration().rectifiedGeometry()); !why.empty()) throw Error(why);
        return f.baseFromCamera;
    } catch (const std::exception& e) {
        note = QObject::tr("no base-frame positions: %1").arg(QString::fromStdString(e.what()));
        return std::nullopt;
    }
}

}  // namespace

// The preview's recording: a new folder when setRecording asked for one, each frame written; a
// failure ends it and says why.
void LiveEngine::recordPreview(const StereoFrame& frame, const hw::StereoSource& src, const hw::sim::SimRig* rig,
                               std::unique_ptr<hw::RecordingWriter>& writer, QString& writerDir) {
    QString wantDir;
    {
        std::lock_guard lock(mutex_);
        wantDir = recordDir_;
    }
    if (wantDir != writerDir) {
        writer.reset();
        writerDir = wantDir;
        if (!wantDir.isEmpty()) {
            try {
                writer = std::make_unique<hw::RecordingWriter>(
                    wantDir.toStdString(), src.calibration(), hw::sim::recordingMetaFor(src, rig), src.surfaces());
            } catch (const std::exception& e) {
                emit failed(tr("recording not started: %1").arg(QString::fromStdString(e.what())));
                std::lock_guard lock(mutex_);
                recordDir_.clear();
                writerDir.clear();
            }
        }
    }
    if (writer) {
        try {
            writer->write(frame, src.groundTruth());
        } catch (const std::exception& e) {
            emit failed(tr("recording stopped: %1").arg(QString::fromStdString(e.what())));
            writer.reset();
            std::lock_guard lock(mutex_);
            recordDir_.clear();
            writerDir.clear();
        }
    }
}

void LiveEngine::loop(QString recognitionDatabase) {
    try {
        hw::SourceOptions options;
        options.calib = sourceCalib_.toStdString();
        hw::OpenedSource opened = hw::openSource(sourceSpec_.toStdString(), settings_, options);
        hw::StereoSource& src = *opened.source;
        hw::sim::SimRig* rig = opened.rig;
        StereoFeatureExtractor extractor(settings_.sift, settings_.stereo, src.calibration());
        std::unique_ptr<hw::RecordingWriter> writer;
        QString writerDir;
        double exposure = exposure_, gain = gain_;
        std::unique_ptr<db::ObjectDatabase> database;
        RecognizerCache recognizers(settings_.recog);
        QString note;
        // Where detections go in the arm's base frame: the rig's own camera pose, or the hand-eye
        // file of a live camera (refused with the reason when it was made for another camera).
        const std::optional<Eigen::Isometry3d> baseFromCamera = baseFrameOf(rig, src, handEye_, sourceSpec_, note);
        if (!recognitionDatabase.isEmpty()) {
            try {
                database = std::make_unique<db::ObjectDatabase>(recognitionDatabase.toStdString(),
                                                                db::ObjectDatabase::Access::ReadOnly);
            } catch (const Error& e) {
                note = QString::fromStdString(e.what());
            }
        }
        // The preview runs the one frame loop (hw/session/frame_loop.h) until Stop or the source's end.
        hw::FrameLoopHooks hooks;
        hooks.stopRequested = [this] { return !running_; };
        hooks.beforeFrame = [&] {
            while (running_ && waitWhilePaused()) {
            }
            if (auto* uvc = dynamic_cast<hw::UvcStereoSource*>(&src)) {
                if (double e = exposure_; !std::isnan(e) && e != exposure) uvc->setControl(hw::CameraControl::Exposure, exposure = e);
                if (double g = gain_; !std::isnan(g) && g != gain) uvc->setControl(hw::CameraControl::Gain, gain = g);
            }
        };
        hooks.onFrame = [&](StereoFrame& frame) {
            recordPreview(frame, src, rig, writer, writerDir);
            StereoFeatureSet set = extractor.process(frame.left, frame.right);
            auto out = std::make_shared<LiveFrame>();
            out->recognitionNote = note;
            if (database) {
                // Rebuilt only when the database changed (a teaching session elsewhere).
                const Recognizer& rec = recognizers.get(*database);
                SceneFeatures scene = stereoScene(set, src.calibration().fx(), frame.left.size());
                Recognition r = rec.recognize(scene);
                for (const auto& d : r.detections) out->detections.push_back(liveDetection(d, scene, baseFromCamera, rec));
                if (rec.featureCount() == 0) out->recognitionNote = tr("the database holds no object features yet");
            }
            describeFrame(*out, frame, set);
            if (rig) describeRig(*out, *rig, frame, rig->defaultMotion().speed_mps);
            else describeSource(*out, src, frame);
            if (writer) out->recordingDir = writerDir, out->recordedFrames = writer->framesWritten();
            publish(std::move(out));
        };
        hw::FrameLoopResult loop = hw::runFrameLoop(src, rig, nullptr, false, {0, false}, hooks);
        if (loop.end == hw::FrameLoopEnd::SourceEnded)
            emit sessionFinished(tr("the source %1 ended after %2 frames").arg(sourceSpec_).arg(loop.frames));
    } catch (const std::exception& e) {
        emit failed(QString::fromStdString(e.what()));
    }
    running_ = false;
}

}  // namespace heft::ui
