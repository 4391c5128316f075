// A network camera: any stream OpenCV's FFmpeg back end opens (MJPEG over HTTP as IP and served
// USB stereo cameras give, RTSP, ...), as one CameraDevice of the live stereo source.
#include "hw/sources/camera_device.h"

#include <opencv2/videoio.hpp>

#include <chrono>
#include <vector>

namespace heft::hw {

namespace {

double steadyNow() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class NetworkCamera : public CameraDevice {
public:
    NetworkCamera(std::string url, double openTimeout_s, double readTimeout_s, double nominalFps)
        : url_(std::move(url)), openTimeout_s_(openTimeout_s), readTimeout_s_(readTimeout_s), nominalFps_(nominalFps) {}
    std::string name() const override { return url_; }
    bool open() override {
        try {
            std::vector<int> params = {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, int(openTimeout_s_ * 1000),
                                       cv::CAP_PROP_READ_TIMEOUT_MSEC, int(readTimeout_s_ * 1000)};
            if (!cap_.open(url_, cv::CAP_FFMPEG, params)) return false;
        } catch (const cv::Exception&) {
            return false;
        }
        drainBacklog();
        return cap_.isOpened();
    }
    bool isOpen() const override { return cap_.isOpened(); }
    void close() override { cap_.release(); }
    bool grab(cv::Mat& image, double& time_s) override {
        if (!cap_.isOpened()) return false;
        if (!held_.empty()) {  // the first live frame, read while draining
            image = held_, time_s = heldTime_s_;
            held_.release();
            return true;
        }
        try {
            if (!cap_.read(image) || image.empty()) return false;
        } catch (const cv::Exception&) {
            return false;
        }
        // The stream carries no capture time: its arrival is the frame's time, and the latency
        // up to it is measured per session against the arm (the camera-arm offset).
        time_s = steadyNow();
        return true;
    }
    bool set(CameraControl, double) override { return false; }  // a network stream is what it is
    double get(CameraControl c) const override {
        if (!cap_.isOpened()) return -1;
        if (c == CameraControl::FrameRate && nominalFps_ > 0) return nominalFps_;
        if (c == CameraControl::FrameRate && measuredFps_ > 0) return measuredFps_;
        if (c == CameraControl::Width) return cap_.get(cv::CAP_PROP_FRAME_WIDTH);
        if (c == CameraControl::Height) return cap_.get(cv::CAP_PROP_FRAME_HEIGHT);
        return -1;
    }

private:
    // FFmpeg reads ahead while it probes the stream at open: those frames come back at once and
    // are old. They are read and dropped until frames arrive at the stream's own pace, whose
    // interval gives the frame rate when the camera was not told one.
    void drainBacklog() {
        constexpr int kMaxBacklog = 200, kPacedFrames = 8;
        constexpr double kBacklogInterval_s = 0.004;  // read faster than this: from FFmpeg's buffer
        cv::Mat image;
        double last = steadyNow();
        std::vector<double> paced;  // arrival times of frames that came at the stream's pace
        for (int n = 0; n < kMaxBacklog && int(paced.size()) < kPacedFrames; ++n) {
            try {
                if (!cap_.read(image) || image.empty()) return;
            } catch (const cv::Exception&) {
                return;
            }
            double now = steadyNow();
            if (now - last > kBacklogInterval_s) paced.push_back(now);
            else paced.clear();
            last = now;
        }
        // The first paced frame may end a backlog early: the rate is taken from the second on.
        if (paced.size() >= 3) measuredFps_ = double(paced.size() - 2) / (paced.back() - paced[1]);
        held_ = image, heldTime_s_ = last;
    }

    std::string url_;
    double openTimeout_s_, readTimeout_s_, nominalFps_, measuredFps_ = 0;
    mutable cv::VideoCapture cap_;
    cv::Mat held_;
    double heldTime_s_ = 0;
};

}  // namespace

std::unique_ptr<CameraDevice> makeNetworkCamera(const std::string& url, double openTimeout_s, double readTimeout_s,
                                                double nominalFps) {
    return std::make_unique<NetworkCamera>(url, openTimeout_s, readTimeout_s, nominalFps);
}

}  // namespace heft::hw
