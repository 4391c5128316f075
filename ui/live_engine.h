#pragma once
// Runs the simulated rig and Algorithm 1 on a thread of its own and publishes each frame's
// result. It never queues: while the GUI has not taken the last frame, newer ones replace it.
#include "ui/live_frame.h"

#include <QObject>

#include <atomic>
#include <mutex>
#include <thread>

namespace heft::hw { struct Settings; }

namespace heft::ui {

class LiveEngine : public QObject {
    Q_OBJECT
public:
    explicit LiveEngine(const hw::Settings& settings, QObject* parent = nullptr);
    ~LiveEngine() override;
    void start();
    void stop();
    bool running() const { return running_; }
    // The newest frame not yet taken, or null.
    LiveFramePtr take();
    qint64 framesProcessed() const { return processed_; }

signals:
    void frameAvailable();
    void failed(QString message);

private:
    void loop();
    const hw::Settings& settings_;
    std::thread thread_;
    std::atomic<bool> running_{false};
    std::atomic<qint64> processed_{0};
    std::mutex mutex_;
    LiveFramePtr pending_;
};

}  // namespace heft::ui
