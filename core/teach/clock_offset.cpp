#include "core/teach/clock_offset.h"

#include "core/error.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>

namespace heft {

namespace {

constexpr double kStep_s = 0.001;
constexpr double kMovedFraction = 0.5;  // a point moved with the gripper: at least half of its image motion

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

ClockOffsetEstimate estimateClockOffset(const std::vector<ClockOffsetFrame>& frames,
                                        const std::function<std::optional<cv::Point2d>(double)>& gripperPixel,
                                        double maxOffset_s, int half) {
    if (frames.size() < 5) throw Error("camera-arm offset: " + std::to_string(frames.size()) + " frames are too few to measure it");
    // Where the gripper is in the first frame: the arm stood still then, at any offset.
    auto start = gripperPixel(frames.front().clock_s - maxOffset_s);
    if (!start) throw Error("camera-arm offset: the arm reported no pose before the first frame");
    const cv::Size size = frames.front().grey.size();
    cv::Rect region = cv::Rect(int(start->x) - half, int(start->y) - half, 2 * half, 2 * half) & cv::Rect(cv::Point(), size);
    if (region.area() < half * half / 4)
        throw Error("camera-arm offset: the gripper is not in the camera's view (is the hand-eye file for this rig?)");
    cv::Mat mask = cv::Mat::zeros(size, CV_8U);
    mask(region).setTo(255);
    std::vector<cv::Point2f> first;
    cv::goodFeaturesToTrack(frames.front().grey, first, 300, 0.01, 4, mask);
    if (first.size() < 8) throw Error("camera-arm offset: no texture to track where the gripper is");

    // Each point followed frame to frame; those lost on the way are dropped.
    std::vector<std::vector<cv::Point2f>> tracks(first.size(), std::vector<cv::Point2f>{});
    std::vector<bool> alive(first.size(), true);
    std::vector<cv::Point2f> prev = first;
    for (size_t i = 0; i < first.size(); ++i) tracks[i].push_back(first[i]);
    for (size_t k = 1; k < frames.size(); ++k) {
        std::vector<cv::Point2f> next;
        std::vector<uchar> ok;
        std::vector<float> err;
        cv::calcOpticalFlowPyrLK(frames[k - 1].grey, frames[k].grey, prev, next, ok, err, cv::Size(21, 21), 3);
        for (size_t i = 0; i < prev.size(); ++i) {
            if (!ok[i]) alive[i] = false;
            tracks[i].push_back(next[i]);
        }
        prev = next;
    }
    // The reported motion in the image at zero offset sets the scale of what "moved with it" is.
    double predictedSpan = 0;
    for (const auto& f : frames)
        if (auto p = gripperPixel(f.clock_s); p) predictedSpan = std::max(predictedSpan, cv::norm(*p - *start));
    if (predictedSpan < 3) throw Error("camera-arm offset: the arm's move shows as under 3 px in the image");
    std::vector<size_t> moving;
    for (size_t i = 0; i < tracks.size(); ++i) {
        if (!alive[i]) continue;
        double span = 0;
        for (const auto& p : tracks[i]) span = std::max(span, double(cv::norm(p - tracks[i][0])));
        if (span > kMovedFraction * predictedSpan) moving.push_back(i);
    }
    if (moving.size() < 4)
        throw Error("camera-arm offset: " + std::to_string(moving.size()) +
                    " tracked points moved with the gripper; 4 are needed (is the hand-eye file for this rig?)");
    // The median motion of the moving points, frame by frame, relative to the first frame.
    std::vector<cv::Point2d> observed;
    for (size_t k = 0; k < frames.size(); ++k) {
        std::vector<double> dx, dy;
        for (size_t i : moving) dx.push_back(tracks[i][k].x - tracks[i][0].x), dy.push_back(tracks[i][k].y - tracks[i][0].y);
        observed.emplace_back(median(dx), median(dy));
    }
    auto cost = [&](double d) -> std::optional<double> {
        auto p0 = gripperPixel(frames.front().clock_s - d);
        if (!p0) return std::nullopt;
        double sum = 0;
        for (size_t k = 0; k < frames.size(); ++k) {
            auto p = gripperPixel(frames[k].clock_s - d);
            if (!p) return std::nullopt;
            cv::Point2d e = (*p - *p0) - observed[k];
            sum += e.dot(e);
        }
        return sum / double(frames.size());
    };
    double best = -1, bestCost = 0;
    for (double d = 0; d <= maxOffset_s + 1e-12; d += kStep_s) {
        auto c = cost(d);
        if (c && (best < 0 || *c < bestCost)) best = d, bestCost = *c;
    }
    if (best < 0) throw Error("camera-arm offset: the arm's reported path does not cover the frames at any offset");
    // A parabola through the best step and its neighbours: sub-millisecond.
    auto lo = cost(best - kStep_s), hi = cost(best + kStep_s);
    if (lo && hi) {
        double denom = *lo - 2 * bestCost + *hi;
        if (denom > 0) best += 0.5 * kStep_s * (*lo - *hi) / denom;
    }
    return {best, std::sqrt(bestCost), int(moving.size()), int(frames.size())};
}

}  // namespace heft
