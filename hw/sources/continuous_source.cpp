#include "hw/sources/continuous_source.h"

#include "core/error.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace heft::hw {

namespace {
double steadyNow() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ContinuousSource::ContinuousSource(std::unique_ptr<StereoSource> source, size_t keep, double stall_s)
    : source_(std::move(source)), keep_(std::max<size_t>(1, keep)), stall_s_(stall_s), thread_([this] { loop(); }) {}

ContinuousSource::~ContinuousSource() {
    stop_ = true;
    thread_.join();  // a read returns within the source's own timeout
}

void ContinuousSource::loop() {
    while (!stop_) {
        std::optional<StereoFrame> f;
        std::string error;
        try {
            f = source_->next();
        } catch (const std::exception& e) {
            error = e.what();
        }
        const double clock = source_->captureClock_s().value_or(steadyNow());
        {
            std::lock_guard lock(mutex_);
            if (!error.empty()) {
                error_ = error;
            } else if (!f) {
                ended_ = true;
            } else {
                waiting_.emplace_back(std::move(*f), clock);
                while (waiting_.size() > keep_) waiting_.pop_front(), ++dropped_;
            }
        }
        arrived_.notify_all();
        if (!error.empty() || !f) return;
    }
}

std::optional<StereoFrame> ContinuousSource::next() {
    std::unique_lock lock(mutex_);
    if (!arrived_.wait_for(lock, std::chrono::duration<double>(stall_s_), [&] { return !waiting_.empty() || !error_.empty() || ended_; })) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.1f s", stall_s_);
        throw Error("the camera " + source_->description() + " delivered no frame for " + buf + ": it has stalled");
    }
    if (waiting_.empty()) {
        if (!error_.empty()) throw Error(error_);
        return std::nullopt;
    }
    auto [frame, clock] = std::move(waiting_.front());
    waiting_.pop_front();
    clock_ = clock;
    return std::move(frame);
}

void ContinuousSource::discardWaiting() {
    std::lock_guard lock(mutex_);
    waiting_.clear();
}

}  // namespace heft::hw
