#include "core/teach/engine_runner.h"

namespace heft {

EngineRunner::EngineRunner(TeachingEngine& engine, size_t capacity, Listener listener)
    : engine_(engine), capacity_(std::max<size_t>(1, capacity)), listener_(std::move(listener)) {
    thread_ = std::thread([this] { loop(); });
}

EngineRunner::~EngineRunner() {
    cancel();
    if (thread_.joinable()) thread_.join();
}

bool EngineRunner::push(StereoFrame frame) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queue_.size() < capacity_ || cancelled_ || error_; });
    if (cancelled_ || error_ || finished_) return false;
    queue_.push_back(std::move(frame));
    changed_.notify_all();
    return true;
}

bool EngineRunner::pushDroppingOldest(StereoFrame frame) {
    std::lock_guard lock(mutex_);
    if (cancelled_ || error_ || finished_) return false;
    if (queue_.size() >= capacity_) queue_.pop_front(), ++dropped_;
    queue_.push_back(std::move(frame));
    changed_.notify_all();
    return true;
}

int64_t EngineRunner::dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
}

void EngineRunner::finish() {
    std::lock_guard lock(mutex_);
    finished_ = true;
    changed_.notify_all();
}

void EngineRunner::pause() {
    std::lock_guard lock(mutex_);
    paused_ = true;
}

void EngineRunner::resume() {
    std::lock_guard lock(mutex_);
    paused_ = false;
    changed_.notify_all();
}

void EngineRunner::cancel() {
    std::lock_guard lock(mutex_);
    cancelled_ = true;
    queue_.clear();
    changed_.notify_all();
}

void EngineRunner::wait() {
    if (thread_.joinable()) thread_.join();
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
}

bool EngineRunner::paused() const {
    std::lock_guard lock(mutex_);
    return paused_;
}

bool EngineRunner::cancelled() const {
    std::lock_guard lock(mutex_);
    return cancelled_;
}

int64_t EngineRunner::processed() const {
    std::lock_guard lock(mutex_);
    return processed_;
}

void EngineRunner::loop() {
    for (;;) {
        StereoFrame frame;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return cancelled_ || (!paused_ && (!queue_.empty() || finished_)); });
            if (cancelled_ || queue_.empty()) return;
            frame = std::move(queue_.front());
            queue_.pop_front();
            changed_.notify_all();
        }
        try {
            auto result = engine_.process(frame);
            if (listener_) listener_(result);
        } catch (...) {
            std::lock_guard lock(mutex_);
            error_ = std::current_exception();
            queue_.clear();
            changed_.notify_all();
            return;
        }
        std::lock_guard lock(mutex_);
        ++processed_;
    }
}

}  // namespace heft
