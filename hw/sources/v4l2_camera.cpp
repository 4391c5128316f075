// The real camera: OpenCV's VideoCapture with the V4L2 back end.
#include "hw/sources/camera_device.h"

#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace heft::hw {

const char* cameraControlName(CameraControl c) {
    switch (c) {
        case CameraControl::Width: return "width";
        case CameraControl::Height: return "height";
        case CameraControl::FrameRate: return "frame rate";
        case CameraControl::Exposure: return "exposure";
        case CameraControl::Gain: return "gain";
    }
    return "?";
}

namespace {

int propertyOf(CameraControl c) {
    switch (c) {
        case CameraControl::Width: return cv::CAP_PROP_FRAME_WIDTH;
        case CameraControl::Height: return cv::CAP_PROP_FRAME_HEIGHT;
        case CameraControl::FrameRate: return cv::CAP_PROP_FPS;
        case CameraControl::Exposure: return cv::CAP_PROP_EXPOSURE;
        case CameraControl::Gain: return cv::CAP_PROP_GAIN;
    }
    return -1;
}

class V4l2Camera : public CameraDevice {
public:
    explicit V4l2Camera(std::string device) : device_(std::move(device)) {}
    std::string name() const override { return device_; }
    bool open() override {
        bool numeric = !device_.empty() && std::all_of(device_.begin(), device_.end(), ::isdigit);
        if (!numeric && !fs::exists(device_)) return false;
        try {
            return numeric ? cap_.open(std::stoi(device_), cv::CAP_V4L2) : cap_.open(device_, cv::CAP_V4L2);
        } catch (const cv::Exception&) {
            return false;
        }
    }
    bool isOpen() const override { return cap_.isOpened(); }
    void close() override { cap_.release(); }
    bool grab(cv::Mat& image, double& time_s) override {
        if (!cap_.isOpened()) return false;
        try {
            if (!cap_.read(image) || image.empty()) return false;
        } catch (const cv::Exception&) {
            return false;
        }
        // V4L2 buffers carry a monotonic timestamp; OpenCV reports it as POS_MSEC when it can.
        double ms = cap_.get(cv::CAP_PROP_POS_MSEC);
        time_s = ms > 0 ? ms / 1000.0
                        : std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
        return true;
    }
    bool set(CameraControl c, double value) override { return cap_.isOpened() && cap_.set(propertyOf(c), value); }
    double get(CameraControl c) const override {
        if (!cap_.isOpened()) return -1;
        double v = cap_.get(propertyOf(c));
        return v == 0 && (c == CameraControl::Exposure || c == CameraControl::Gain) ? v : (v > 0 ? v : -1);
    }

private:
    std::string device_;
    mutable cv::VideoCapture cap_;
};

}  // namespace

std::unique_ptr<CameraDevice> makeV4l2Camera(const std::string& device) { return std::make_unique<V4l2Camera>(device); }

std::vector<VideoDeviceInfo> listVideoDevices() {
    std::vector<VideoDeviceInfo> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/dev", ec)) {
        std::string n = e.path().filename().string();
        if (n.rfind("video", 0) != 0) continue;
        VideoDeviceInfo info{e.path().string(), ""};
        std::ifstream name("/sys/class/video4linux/" + n + "/name");
        std::getline(name, info.name);
        out.push_back(info);
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
    return out;
}

std::string describeVideoDevices() {
    auto devices = listVideoDevices();
    if (devices.empty()) return "no video devices found (/dev/video* is empty: no camera attached, or no access)";
    std::string s = "video devices found:";
    for (const auto& d : devices) s += "\n  " + d.path + (d.name.empty() ? "" : " (" + d.name + ")");
    return s;
}

}  // namespace heft::hw
