#include "hw/background_recording.h"

#include "core/error.h"

namespace heft::hw {

BackgroundRecording::BackgroundRecording(const std::string& dir, const StereoCalibration& rectified, const RecordingMeta& meta)
    : dir_(dir), writer_(dir, rectified, meta, nullptr), thread_([this] { writeLoop(); }) {}

BackgroundRecording::~BackgroundRecording() {
    {
        std::lock_guard lock(mutex_);
        closing_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void BackgroundRecording::add(const StereoFrame& frame) {
    {
        std::lock_guard lock(mutex_);
        if (!error_.empty()) return;  // finish() says why
        queue_.push_back(frame);
    }
    wake_.notify_one();
}

int64_t BackgroundRecording::finish() {
    std::unique_lock lock(mutex_);
    drained_.wait(lock, [&] { return (queue_.empty() && !writing_) || !error_.empty(); });
    if (!error_.empty()) throw Error("recording into " + dir_ + " failed: " + error_);
    return writer_.framesWritten();
}

void BackgroundRecording::writeLoop() {
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return closing_ || !queue_.empty(); });
        if (queue_.empty()) return;  // closing, everything written
        StereoFrame frame = std::move(queue_.front());
        queue_.pop_front();
        writing_ = true;
        lock.unlock();
        std::string failed;
        try {
            writer_.write(frame, nullptr);
        } catch (const std::exception& e) {
            failed = e.what();
        }
        lock.lock();
        writing_ = false;
        if (!failed.empty() && error_.empty()) error_ = failed, queue_.clear();
        drained_.notify_all();
    }
}

}  // namespace heft::hw
