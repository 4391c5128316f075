#pragma once
// A recording written while a live session teaches (`--record DIR`): the frames the engine
// processed, with the arm state each was paired with, written on a thread of its own so that
// encoding images never holds up the engine. Replaying the folder (`--source recording:DIR`)
// feeds the engine exactly those frames again, so it gives the same snapshots.
#include "hw/recording.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace heft::hw {

class BackgroundRecording {
public:
    // Creates the folder and its calib.yml/meta.yml (heft::Error naming it when it cannot, or when
    // it already holds a recording).
    BackgroundRecording(const std::string& dir, const StereoCalibration& rectified, const RecordingMeta& meta);
    ~BackgroundRecording();  // writes what is queued, then returns
    BackgroundRecording(const BackgroundRecording&) = delete;
    BackgroundRecording& operator=(const BackgroundRecording&) = delete;

    void add(const StereoFrame& frame);  // any thread; the images are shared, not copied
    // Waits until every frame added is written; throws heft::Error when a write failed (the disk
    // full, the folder gone): the frames before it stay a readable recording.
    int64_t finish();
    const std::string& dir() const { return dir_; }

private:
    void writeLoop();

    std::string dir_;
    RecordingWriter writer_;
    std::mutex mutex_;
    std::condition_variable wake_, drained_;
    std::deque<StereoFrame> queue_;
    bool writing_ = false, closing_ = false;
    std::string error_;
    std::thread thread_;
};

}  // namespace heft::hw
