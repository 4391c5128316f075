#pragma once
// Runs the simulated rig and Algorithm 1 on a thread of its own and publishes each frame's
// result. It never queues: while the GUI has not taken the last frame, newer ones replace it.
#include "hw/sim/sim_params.h"
#include "ui/live_frame.h"

#include <QObject>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace heft { struct StereoFrame; }
namespace heft::hw { struct Settings; }
namespace heft::hw { class StereoSource; class Arm; class RecordingWriter; struct SessionFrame; }
namespace heft::hw::sim { class SimRig; }

namespace heft::ui {

// A teaching session the window asks for: stored snapshot by snapshot into `database`.
struct SessionPlan {
    bool armTraining = true;
    QString object;      // for object teaching
    QString database;    // path of the object database
    int maxSnapshots = 0;  // 0: the whole motion (the session plans its snapshots: hw/session/snapshot_plan.h)
    bool resume = false;   // add snapshots to an object the database holds (an incomplete one)
    bool cameraRate = false;  // the rig at its own frame rate in real time, dropping what the engine cannot take
    // A live camera (hw::isLiveCamera) with the arm that moves the object and the hand-eye file;
    // empty source: the simulated rig.
    QString source, calib, arm, handEye;
    std::optional<hw::sim::GraspAngles> grasp;  // another grasp of a taught object: how the simulated rig holds it (sim.grasp_yaw_deg, sim.grasp_pitch_deg)
};

class LiveEngine : public QObject {
    Q_OBJECT
public:
    explicit LiveEngine(const hw::Settings& settings, QObject* parent = nullptr);
    ~LiveEngine() override;
    // The source of the next preview (hw/source_spec.h): "sim" (default), "recording:DIR",
    // "euroc:DIR", "uvc:DEV[,DEV]", ...; calib is the calibration for folder: and uvc: sources.
    void setSource(const QString& spec, const QString& calib = QString());
    // A live camera's hand-eye file (heft calibrate-hand-eye): the preview's detections are also
    // placed in the arm's base frame (the simulated rig knows its own). Empty: none.
    void setHandEye(const QString& path) { handEye_ = path; }  // for the next start
    const QString& sourceSpec() const { return sourceSpec_; }
    // Records the preview's frames into `dir` from the next frame on (a new folder); an empty dir
    // ends the recording. Failures arrive through failed().
    void setRecording(const QString& dir);
    // Live cameras: exposure and gain for the next frames (NaN: leave as is).
    void setCameraControls(double exposure, double gain);
    // Preview: stereo features, and recognition against `database` when it is not empty.
    void start(const QString& recognitionDatabase = QString());
    void startSession(const SessionPlan& plan);
    // Stops the engine and the arm now (the session stays stored as far as it got, incomplete);
    // waits for the engine's thread.
    void stop();
    // The same without waiting (the emergency stop): the session stops between two frames, the
    // simulated arm with it; running() is false at once, the thread is joined by the next start.
    void requestStop();
    bool running() const { return running_; }
    // Holds the session where it is: no frames are taken, so the simulated arm (which moves with
    // the simulation clock) holds too. stop() still works while paused.
    void setPaused(bool paused) { paused_ = paused; }
    bool paused() const { return paused_; }
    // The newest frame not yet taken, or null.
    LiveFramePtr take();
    qint64 framesProcessed() const { return processed_; }

signals:
    void frameAvailable();
    void failed(QString message);
    void sessionFinished(QString summary);
    // A teaching session that ran to its end and is stored complete (the operator reviews it).
    void objectStored(QString object);
    // What the session says once: where a resumed session goes on, a check it turns off.
    void sessionNote(QString line);

private:
    void loop(QString recognitionDatabase);
    void recordPreview(const StereoFrame& frame, const hw::StereoSource& src, const hw::sim::SimRig* rig,
                       std::unique_ptr<hw::RecordingWriter>& writer, QString& writerDir);
    void sessionLoop(SessionPlan plan);
    void publish(std::shared_ptr<LiveFrame> out);
    bool waitWhilePaused();  // true (after a short sleep) while paused
    static void describeRig(LiveFrame& out, const hw::sim::SimRig& rig, const StereoFrame& frame, double speed_mps);
    struct SessionTally;
    // A session's frame as the live view shows it; `tally` keeps the verdicts of its snapshots.
    static std::shared_ptr<LiveFrame> liveFrameOf(const hw::SessionFrame& f, const QString& title, SessionTally& tally);
    static void describeSource(LiveFrame& out, const hw::StereoSource& source, const StereoFrame& frame);
    const hw::Settings& settings_;
    std::thread thread_;
    std::atomic<bool> running_{false};
    std::atomic<bool> paused_{false};
    std::atomic<qint64> processed_{0};
    std::mutex mutex_;
    LiveFramePtr pending_;
    QString sourceSpec_ = "sim", sourceCalib_, handEye_;
    QString recordDir_;  // guarded by mutex_
    std::atomic<double> exposure_{0.0 / 0.0}, gain_{0.0 / 0.0};
    // A live session's arm while it runs: the emergency stop stops it at once, from the GUI thread.
    std::mutex liveArmMutex_;
    hw::Arm* liveArm_ = nullptr;
};

}  // namespace heft::ui
