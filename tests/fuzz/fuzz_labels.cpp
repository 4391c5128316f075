// A label folder as `heft labels import` reads it: the input is one image's label JSON, beside
// an 8-bit mask it may or may not name correctly.
#include "core/label/label_files.h"
#include "fuzz_target.h"

#include <opencv2/imgcodecs.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        auto d = heft::fuzz::scratch() / "labels";
        std::filesystem::create_directories(d);
        cv::Mat mask(24, 32, CV_8UC1, cv::Scalar(0));
        mask(cv::Rect(4, 4, 10, 10)).setTo(2);
        cv::imwrite((d / "scene.png").string(), mask);
        return d.string();
    }();
    heft::fuzz::writeInput("labels/scene.json", {reinterpret_cast<const char*>(data), size});
    heft::fuzz::expectCleanRefusal([&] { heft::readLabelFiles(dir); }, dir);
    return 0;
}
