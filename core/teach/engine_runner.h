#pragma once
// Runs a TeachingEngine on its own thread: frames arrive through a bounded queue (push blocks
// while it is full, so a fast source cannot run ahead of the engine without limit), results go to
// a listener on the engine thread. Pause, resume and cancel take effect between frames.
#include "core/teach/teaching_engine.h"

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace heft {

class EngineRunner {
public:
    using Listener = std::function<void(std::shared_ptr<const FrameResult>)>;
    EngineRunner(TeachingEngine& engine, size_t queueCapacity, Listener listener);
    ~EngineRunner();  // cancels and joins
    EngineRunner(const EngineRunner&) = delete;
    EngineRunner& operator=(const EngineRunner&) = delete;

    // Queues a frame, waiting while the queue is full. False once cancelled or failed.
    bool push(StereoFrame frame);
    // A live source cannot wait: queues the frame at once, dropping the oldest queued (unprocessed)
    // frame when the queue is full. False once cancelled or failed.
    bool pushDroppingOldest(StereoFrame frame);
    int64_t dropped() const;  // frames pushDroppingOldest dropped
    // No more frames: the engine finishes the queue and stops.
    void finish();
    void pause();
    void resume();
    // Drops the queued frames and stops after the frame in progress.
    void cancel();
    // Waits for the engine thread; rethrows the engine's error, if it failed.
    void wait();

    bool paused() const;
    bool cancelled() const;
    int64_t processed() const;

private:
    void loop();

    TeachingEngine& engine_;
    size_t capacity_;
    Listener listener_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<StereoFrame> queue_;
    bool finished_ = false, paused_ = false, cancelled_ = false;
    int64_t processed_ = 0, dropped_ = 0;
    std::exception_ptr error_;
    std::thread thread_;
};

}  // namespace heft
