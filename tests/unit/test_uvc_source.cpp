// The live stereo source on a scripted fake camera (a V4L2-like device without the hardware):
// software pairing by timestamp, side-by-side frames, a pulled cable, a frame size that changes.
#include "core/error.h"
#include "hw/sources/uvc_stereo_source.h"

#include <gtest/gtest.h>

#include <deque>

using namespace heft;
using namespace heft::hw;

namespace {

struct FakeFrame {
    double time_s;
    cv::Size size{64, 48};
    bool fail = false;  // the cable is pulled here
};

// A camera that plays a script of frames; each frame's pixels carry its timestamp (in ms).
class FakeCamera : public CameraDevice {
public:
    FakeCamera(std::string name, std::deque<FakeFrame> script, int opensFailing = 0)
        : name_(std::move(name)), script_(std::move(script)), opensFailing_(opensFailing) {}
    std::string name() const override { return name_; }
    bool open() override {
        ++opens;
        if (opens > 1 && opensFailing_ > 0) {
            --opensFailing_;
            return false;
        }
        return open_ = true;
    }
    bool isOpen() const override { return open_; }
    void close() override { open_ = false; }
    bool grab(cv::Mat& image, double& t) override {
        if (!open_ || script_.empty()) return false;
        FakeFrame f = script_.front();
        script_.pop_front();
        if (f.fail) {
            open_ = false;
            return false;
        }
        image = cv::Mat(f.size, CV_8UC1, cv::Scalar(int(f.time_s * 1000) % 256));
        t = f.time_s;
        return true;
    }
    bool set(CameraControl c, double v) override {
        if (c != CameraControl::Exposure) return false;
        exposure = v;
        return true;
    }
    double get(CameraControl c) const override { return c == CameraControl::FrameRate ? 20.0 : exposure; }
    int opens = 0;
    double exposure = -1;

private:
    std::string name_;
    std::deque<FakeFrame> script_;
    bool open_ = false;
    int opensFailing_ = 0;
};

StereoCalibration calib(cv::Size s) { return StereoCalibration::rectified(s, 50, 50, s.width / 2.0, s.height / 2.0, 0.1); }

UvcParams fastReconnect() {
    UvcParams p;
    p.reconnect_attempts = 3;
    p.reconnect_interval_s = 0.001;
    return p;
}

std::vector<std::unique_ptr<CameraDevice>> devices(std::unique_ptr<FakeCamera> a, std::unique_ptr<FakeCamera> b = {}) {
    std::vector<std::unique_ptr<CameraDevice>> d;
    d.push_back(std::move(a));
    if (b) d.push_back(std::move(b));
    return d;
}

}  // namespace

TEST(UvcSource, PairsTwoCamerasByTimestamp) {
    // The right camera starts 30 ms late: its first frame pairs with the left's second.
    auto left = std::make_unique<FakeCamera>("L", std::deque<FakeFrame>{{0.000}, {0.050}, {0.100}, {0.150}});
    auto right = std::make_unique<FakeCamera>("R", std::deque<FakeFrame>{{0.052}, {0.103}, {0.149}});
    UvcStereoSource src(devices(std::move(left), std::move(right)), calib({64, 48}), fastReconnect());
    EXPECT_DOUBLE_EQ(src.frameRate_hz(), 20.0);
    auto f = src.next();
    ASSERT_TRUE(f);
    EXPECT_NEAR(src.lastPairingError_s(), 0.002, 1e-9);
    EXPECT_EQ(f->left.at<uint8_t>(0, 0), 50);
    EXPECT_EQ(f->right.at<uint8_t>(0, 0), 52);
    f = src.next();
    ASSERT_TRUE(f);
    EXPECT_NEAR(src.lastPairingError_s(), 0.003, 1e-9);
    EXPECT_NEAR(f->time_s, 0.0505, 1e-9);  // midpoints of the pairs, from the first pair
    EXPECT_GT(src.measuredFps(), 15.0);
}

TEST(UvcSource, SplitsSideBySideFrames) {
    auto cam = std::make_unique<FakeCamera>("SBS", std::deque<FakeFrame>{{0.0, {128, 48}}, {0.05, {128, 48}}});
    FakeCamera* raw = cam.get();
    UvcStereoSource src(devices(std::move(cam)), calib({64, 48}), fastReconnect());
    EXPECT_TRUE(src.sideBySide());
    auto f = src.next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->left.size(), cv::Size(64, 48));
    EXPECT_EQ(f->right.size(), cv::Size(64, 48));
    EXPECT_TRUE(src.setControl(CameraControl::Exposure, 120));
    EXPECT_EQ(raw->exposure, 120);
    EXPECT_FALSE(src.setControl(CameraControl::Gain, 3));  // the fake has no gain
}

TEST(UvcSource, ReconnectsAfterThePulledCable) {
    auto cam = std::make_unique<FakeCamera>(
        "L", std::deque<FakeFrame>{{0.0, {128, 48}}, {0.05, {128, 48}, true}, {0.10, {128, 48}}, {0.15, {128, 48}}},
        /*opensFailing=*/2);
    UvcStereoSource src(devices(std::move(cam)), calib({64, 48}), fastReconnect());
    ASSERT_TRUE(src.next());
    auto f = src.next();  // the cable is pulled, two reopen attempts fail, the third succeeds
    ASSERT_TRUE(f);
    EXPECT_EQ(src.reconnects(), 1);
    EXPECT_EQ(src.state(), UvcState::Streaming);
    EXPECT_NEAR(f->time_s, 0.10, 1e-9);
}

TEST(UvcSource, GivesUpWithAClearMessage) {
    auto cam = std::make_unique<FakeCamera>("/dev/fake0", std::deque<FakeFrame>{{0.0, {128, 48}}, {0.05, {128, 48}, true}},
                                            /*opensFailing=*/100);
    UvcStereoSource src(devices(std::move(cam)), calib({64, 48}), fastReconnect());
    ASSERT_TRUE(src.next());
    try {
        src.next();
        FAIL() << "a camera that never comes back must end the source";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/fake0 stopped delivering"), std::string::npos) << e.what();
    }
    EXPECT_EQ(src.state(), UvcState::Failed);
}

TEST(UvcSource, RefusesAChangingFrameSize) {
    auto cam = std::make_unique<FakeCamera>("C", std::deque<FakeFrame>{{0.0, {128, 48}}, {0.05, {160, 48}}});
    UvcStereoSource src(devices(std::move(cam)), calib({64, 48}), fastReconnect());
    ASSERT_TRUE(src.next());
    try {
        src.next();
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("changed its frame size from 128x48 to 160x48"), std::string::npos) << e.what();
    }
}

TEST(UvcSource, RefusesFramesTheCalibrationIsNotFor) {
    auto cam = std::make_unique<FakeCamera>("C", std::deque<FakeFrame>{{0.0, {128, 48}}});
    UvcStereoSource src(devices(std::move(cam)), calib({320, 240}), fastReconnect());
    EXPECT_THROW(src.next(), Error);
}

TEST(UvcSource, AMissingDeviceListsWhatWasFound) {
    std::vector<std::unique_ptr<CameraDevice>> d;
    d.push_back(makeV4l2Camera("/dev/video99"));
    try {
        UvcStereoSource src(std::move(d), calib({64, 48}), fastReconnect());
        FAIL();
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("cannot open /dev/video99"), std::string::npos) << m;
        EXPECT_NE(m.find("video devices"), std::string::npos) << m;
    }
}
