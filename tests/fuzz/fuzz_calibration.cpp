// Calibration files as every command's --calib reads them: OpenCV stereo YAML, Middlebury
// calib.txt (detected by its cam0= line), and EuRoC sensor.yaml pairs (an input holding
// "\n====\n" is split into cam0/sensor.yaml and cam1/sensor.yaml). A calibration that loads is
// also used to rectify a pair of its own size, as a recording would.
#include "core/calibration.h"
#include "fuzz_target.h"

#include <opencv2/core.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string_view bytes(reinterpret_cast<const char*>(data), size);
    std::string path;
    if (auto split = bytes.find("\n====\n"); split != std::string_view::npos) {
        std::filesystem::create_directories(heft::fuzz::scratch() / "euroc/cam0");
        std::filesystem::create_directories(heft::fuzz::scratch() / "euroc/cam1");
        heft::fuzz::writeInput("euroc/cam0/sensor.yaml", bytes.substr(0, split));
        heft::fuzz::writeInput("euroc/cam1/sensor.yaml", bytes.substr(split + 6));
        path = (heft::fuzz::scratch() / "euroc").string();
    } else {
        path = heft::fuzz::writeInput("calib.yml", bytes);
    }
    heft::fuzz::expectCleanRefusal(
        [&] {
            auto c = heft::StereoCalibration::load(path, cv::Size(64, 48));
            cv::Size s = c.imageSize();
            if (s.area() <= 0) std::abort();
            if (s.area() <= 1'000'000) {  // 1 Mpx at most: the maps of larger ones take seconds (under ASan)
                cv::Mat l(s, CV_8UC3, cv::Scalar(7, 8, 9)), r = l.clone(), lo, ro;
                c.rectify(l, r, lo, ro);
            }
        },
        path);
    return 0;
}
