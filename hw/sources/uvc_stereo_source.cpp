#include "hw/sources/uvc_stereo_source.h"

#include "core/error.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <thread>

namespace heft::hw {

namespace {
std::string deviceList(const UvcParams& p) {
    if (p.kind == "uvc") return "; " + describeVideoDevices();
    return " (nothing answered within the open timeout, or it is not a stream FFmpeg reads: is the camera serving?)";
}
std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }
}  // namespace

UvcStereoSource::UvcStereoSource(std::vector<std::unique_ptr<CameraDevice>> devices, StereoCalibration calib,
                                 UvcParams params)
    : devices_(std::move(devices)), calib_(std::move(calib)), params_(params) {
    if (devices_.empty() || devices_.size() > 2) throw Error("uvc: give one side-by-side device or two devices");
    if (params_.max_pairing_error_s <= 0) throw Error("uvc: the pairing tolerance must be positive");
    for (auto& d : devices_) {
        if (!d->open()) throw Error(params_.kind + ": cannot open " + d->name() + deviceList(params_));
        if (params_.width > 0) d->set(CameraControl::Width, params_.width);
        if (params_.height > 0) d->set(CameraControl::Height, params_.height);
        if (params_.fps > 0) d->set(CameraControl::FrameRate, params_.fps);
    }
    double fps = devices_[0]->get(CameraControl::FrameRate);
    if (fps > 0) frameRate_ = fps;
}

std::string UvcStereoSource::description() const {
    std::string s = params_.kind + " ";
    for (size_t i = 0; i < devices_.size(); ++i) {
        if (i) s += ',';
        s += devices_[i]->name();
    }
    return s + (sideBySide() ? " (side by side)" : "");
}

bool UvcStereoSource::reconnect(size_t i) {
    state_ = UvcState::Reconnecting;
    auto& d = *devices_[i];
    for (int attempt = 0; attempt < params_.reconnect_attempts; ++attempt) {
        d.close();
        std::this_thread::sleep_for(std::chrono::duration<double>(params_.reconnect_interval_s));
        if (d.open()) {
            if (params_.width > 0) d.set(CameraControl::Width, params_.width);
            if (params_.height > 0) d.set(CameraControl::Height, params_.height);
            ++reconnects_;
            state_ = UvcState::Streaming;
            return true;
        }
    }
    state_ = UvcState::Failed;
    return false;
}

bool UvcStereoSource::grabFrom(size_t i, cv::Mat& image, double& t) {
    auto& d = *devices_[i];
    if (d.grab(image, t)) return true;
    if (!reconnect(i)) return false;
    return d.grab(image, t);
}

std::optional<StereoFrame> UvcStereoSource::next() {
    cv::Mat raw[2];
    double t[2] = {0, 0};
    for (size_t i = 0; i < devices_.size(); ++i)
        if (!grabFrom(i, raw[i], t[i]))
            throw Error(params_.kind + ": " + devices_[i]->name() + " stopped delivering frames and did not come back after " +
                        std::to_string(params_.reconnect_attempts) + " reopen attempts" + deviceList(params_));
    if (devices_.size() == 2) {
        // Software pairing: drop the older frame until the two are within the tolerance.
        for (int tries = 0; std::abs(t[0] - t[1]) > params_.max_pairing_error_s; ++tries) {
            if (tries > 10)
                throw Error(params_.kind + ": " + devices_[0]->name() + " and " + devices_[1]->name() +
                            " never deliver frames within " + std::to_string(params_.max_pairing_error_s * 1000) +
                            " ms of each other (last " + std::to_string(std::abs(t[0] - t[1]) * 1000) + " ms)");
            size_t older = t[0] < t[1] ? 0 : 1;
            if (!grabFrom(older, raw[older], t[older]))
                throw Error(params_.kind + ": " + devices_[older]->name() + " stopped delivering frames");
        }
    }
    for (size_t i = 0; i < devices_.size(); ++i) {
        if (frameSize_[i].empty()) frameSize_[i] = raw[i].size();
        if (raw[i].size() != frameSize_[i])
            throw Error(params_.kind + ": " + devices_[i]->name() + " changed its frame size from " + sizeText(frameSize_[i]) +
                        " to " + sizeText(raw[i].size()) + "; the session stops (the calibration is for one size)");
    }
    cv::Mat left, right;
    if (sideBySide()) {
        if (raw[0].cols % 2) throw Error(params_.kind + ": " + devices_[0]->name() + " side-by-side frame has an odd width");
        int half = raw[0].cols / 2;
        left = raw[0].colRange(0, half), right = raw[0].colRange(half, raw[0].cols);
    } else {
        left = raw[0], right = raw[1];
    }
    if (left.size() != right.size() || left.type() != right.type())
        throw Error("uvc: the left and right images differ in size or channels (" + sizeText(left.size()) + " vs " +
                    sizeText(right.size()) + ")");
    if (left.size() != calib_.imageSize())
        throw Error("uvc: the cameras deliver " + sizeText(left.size()) + " but the calibration " + calib_.origin() +
                    " is for " + sizeText(calib_.imageSize()));
    pairingError_ = devices_.size() == 2 ? std::abs(t[0] - t[1]) : 0.0;
    double now = devices_.size() == 2 ? 0.5 * (t[0] + t[1]) : t[0];
    if (t0_ < 0) t0_ = now;
    if (lastTime_ >= 0 && now > lastTime_) fps_ = fps_ > 0 ? 0.9 * fps_ + 0.1 / (now - lastTime_) : 1.0 / (now - lastTime_);
    lastTime_ = now;
    StereoFrame f;
    f.index = index_++;
    f.time_s = now - t0_;
    calib_.rectify(left.clone(), right.clone(), f.left, f.right);
    return f;
}

bool UvcStereoSource::setControl(CameraControl c, double value) {
    bool any = false;
    for (auto& d : devices_) any = d->set(c, value) || any;
    return any;
}

double UvcStereoSource::control(CameraControl c) const { return devices_[0]->get(c); }

}  // namespace heft::hw
