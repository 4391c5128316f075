// A recording folder as `--source DIR` reads it: meta.yml and frames.csv from the input (split at
// "\n====\n"), the calibration and two frames of images written once. Frames are read to the end.
#include "hw/recording.h"
#include "core/calibration.h"
#include "fuzz_target.h"

#include <opencv2/imgcodecs.hpp>

namespace {

std::string recordingFolder() {
    auto dir = heft::fuzz::scratch() / "recording";
    std::filesystem::create_directories(dir / "left");
    std::filesystem::create_directories(dir / "right");
    heft::StereoCalibration::rectified({32, 24}, 30, 30, 16, 12, 0.1).save((dir / "calib.yml").string());
    cv::Mat image(24, 32, CV_8UC3, cv::Scalar(90, 120, 150));
    for (const char* side : {"left", "right"})
        for (const char* name : {"000000.png", "000001.png"}) cv::imwrite((dir / side / name).string(), image);
    return dir.string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = recordingFolder();
    std::string_view bytes(reinterpret_cast<const char*>(data), size);
    auto split = bytes.find("\n====\n");
    std::string_view meta = split == std::string_view::npos ? std::string_view() : bytes.substr(0, split);
    std::string_view frames = split == std::string_view::npos ? bytes : bytes.substr(split + 6);
    if (meta.empty())
        std::filesystem::remove(heft::fuzz::scratch() / "recording/meta.yml");  // meta.yml is optional
    else
        heft::fuzz::writeInput("recording/meta.yml", meta);
    heft::fuzz::writeInput("recording/frames.csv", frames);
    heft::fuzz::expectCleanRefusal(
        [&] {
            heft::hw::RecordingSource source(dir);
            for (int k = 0; k < 4 && source.next(); ++k) {
            }
        },
        dir);
    return 0;
}
