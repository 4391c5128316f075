#pragma once
// One camera as the live stereo source sees it: opened, grabbed, its controls set. The real one
// is OpenCV's VideoCapture on V4L2; the tests drive the same source with a scripted fake.
#include <opencv2/core/mat.hpp>

#include <memory>
#include <string>
#include <vector>

namespace heft::hw {

enum class CameraControl { Width, Height, FrameRate, Exposure, Gain };
const char* cameraControlName(CameraControl c);

class CameraDevice {
public:
    virtual ~CameraDevice() = default;
    virtual std::string name() const = 0;
    virtual bool open() = 0;  // false when the device is absent or busy
    virtual bool isOpen() const = 0;
    virtual void close() = 0;
    // The next image and its capture time (seconds, monotonic). False when the device stopped
    // delivering (unplugged, or an I/O error).
    virtual bool grab(cv::Mat& image, double& time_s) = 0;
    // False when the device has no such control or refused the value.
    virtual bool set(CameraControl control, double value) = 0;
    virtual double get(CameraControl control) const = 0;  // < 0 when unknown
};

// A V4L2 device through cv::VideoCapture: "/dev/videoN" or "N".
std::unique_ptr<CameraDevice> makeV4l2Camera(const std::string& device);

// A network stream through cv::VideoCapture's FFmpeg back end ("http://HOST:PORT/PATH", "rtsp://...").
// A read that waits longer than readTimeout_s fails (a stalled camera); nominalFps 0: the rate is
// measured from the stream.
std::unique_ptr<CameraDevice> makeNetworkCamera(const std::string& url, double openTimeout_s, double readTimeout_s,
                                                double nominalFps);

struct VideoDeviceInfo {
    std::string path;  // /dev/videoN
    std::string name;  // from /sys/class/video4linux/videoN/name, when readable
};
// The video devices this machine has (none in a container or CI).
std::vector<VideoDeviceInfo> listVideoDevices();
std::string describeVideoDevices();  // "none found" or one line each

}  // namespace heft::hw
