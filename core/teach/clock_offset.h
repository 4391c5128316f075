#pragma once
// The time offset between a camera and an arm, measured once per live session: a short move of
// the gripper is watched in the images (points tracked by optical flow where the gripper is) and
// compared with the path the arm reports, shifted by each candidate offset; the offset whose
// shifted path moves like the tracked points is the camera's delay behind the arm's states.
// A camera that gives no capture times (a network stream) has latency and clock offset as one
// quantity: this is what pairs each frame with the arm's state it shows.
#include <opencv2/core.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace heft {

struct ClockOffsetFrame {
    cv::Mat grey;      // left image
    double clock_s;    // its capture (arrival) time on the arm drivers' clock
};

struct ClockOffsetEstimate {
    double offset_s = 0;   // the frame at clock t shows the arm as it reported itself at t - offset
    double rms_px = 0;     // of the tracked motion against the shifted reported path
    int points = 0;        // tracked points that moved with the gripper
    int frames = 0;
};

// `gripperPixel(t)`: where the reported gripper reference point projects into the left image at
// arm time t (nothing outside the reported span). Searches offsets in [0, maxOffset_s]; throws
// heft::Error saying why when nothing in view moved with the gripper.
ClockOffsetEstimate estimateClockOffset(const std::vector<ClockOffsetFrame>& frames,
                                        const std::function<std::optional<cv::Point2d>(double)>& gripperPixel,
                                        double maxOffset_s, int regionHalfSide_px = 90);

}  // namespace heft
