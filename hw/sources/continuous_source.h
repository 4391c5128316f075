#pragma once
// A live source read without pause on a thread of its own: a camera read late hands out frames
// that waited in its buffers (a network stream's socket, V4L2's queue) stamped with the time they
// were read, not when they came. Frames wait here instead, stamped on arrival, the oldest dropped
// beyond a few (counted), until the session takes them.
#include "hw/stereo_source.h"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

namespace heft::hw {

class ContinuousSource : public StereoSource {
public:
    // A camera that delivers nothing for stall_s has stalled: next() says so (the session stops the
    // arm at once instead of waiting for the device's own timeouts and reopen attempts).
    explicit ContinuousSource(std::unique_ptr<StereoSource> source, size_t keep = 4, double stall_s = 1.0);
    ~ContinuousSource() override;
    std::string description() const override { return source_->description(); }
    const StereoCalibration& calibration() const override { return source_->calibration(); }
    double frameRate_hz() const override { return source_->frameRate_hz(); }
    // The oldest waiting frame (waiting for one); the source's error once it failed.
    std::optional<StereoFrame> next() override;
    std::optional<double> captureClock_s() const override { return clock_; }
    // Frames that came while nobody took them (before a measurement that needs fresh ones).
    void discardWaiting();
    int64_t dropped() const { return dropped_; }

private:
    void loop();
    std::unique_ptr<StereoSource> source_;
    size_t keep_;
    double stall_s_;
    std::mutex mutex_;
    std::condition_variable arrived_;
    std::deque<std::pair<StereoFrame, double>> waiting_;
    std::string error_;
    bool ended_ = false;
    std::optional<double> clock_;
    std::atomic<int64_t> dropped_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace heft::hw
