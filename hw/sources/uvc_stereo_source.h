#pragma once
// Live stereo from UVC cameras: two devices paired in software by timestamp, or one device that
// delivers both views side by side in one frame (left half, right half). A pulled cable pauses
// the stream while the source tries to reopen the device; only when that fails does next() throw.
#include "hw/sources/camera_device.h"
#include "hw/stereo_source.h"

#include <memory>
#include <string>
#include <vector>

namespace heft::hw {

struct UvcParams {
    double max_pairing_error_s = 0.010;  // s: two frames further apart than this are not a pair
    int reconnect_attempts = 20;         // reopen tries after a device stops delivering
    double reconnect_interval_s = 0.25;  // s between the tries
    int width = 0, height = 0;           // px requested of each device (0: its default)
    double fps = 0;                      // Hz requested of each device (0: its default)
    std::string kind = "uvc";            // the source's kind in its description and errors ("stream": a network camera)
};

enum class UvcState { Streaming, Reconnecting, Failed };

class UvcStereoSource : public StereoSource {
public:
    // devices: one (side by side) or two (left, right). Throws heft::Error listing the machine's
    // video devices when one cannot be opened, or when the calibration's size is not what it delivers.
    UvcStereoSource(std::vector<std::unique_ptr<CameraDevice>> devices, StereoCalibration calib, UvcParams params);
    std::string description() const override;
    const StereoCalibration& calibration() const override { return calib_; }
    double frameRate_hz() const override { return frameRate_; }
    std::optional<StereoFrame> next() override;
    std::optional<double> captureClock_s() const override { return lastTime_ >= 0 ? std::optional(lastTime_) : std::nullopt; }

    double lastPairingError_s() const { return pairingError_; }
    double measuredFps() const { return fps_; }
    UvcState state() const { return state_; }
    int reconnects() const { return reconnects_; }
    bool sideBySide() const { return devices_.size() == 1; }
    // Exposure and gain where the devices support them; false when none did.
    bool setControl(CameraControl control, double value);
    double control(CameraControl control) const;

private:
    bool grabFrom(size_t i, cv::Mat& image, double& t);
    bool reconnect(size_t i);
    cv::Size deliveredSize(const cv::Mat& raw) const;

    std::vector<std::unique_ptr<CameraDevice>> devices_;
    StereoCalibration calib_;
    UvcParams params_;
    double frameRate_ = 30;
    double pairingError_ = 0, fps_ = 0, lastTime_ = -1;
    UvcState state_ = UvcState::Streaming;
    int reconnects_ = 0;
    int64_t index_ = 0;
    double t0_ = -1;
    cv::Size frameSize_[2];
};

}  // namespace heft::hw
