// A photograph truth file as `heft recognize-eval --truth` reads it (the museum set's format),
// against a folder with one image and a database of two objects.
#include "core/eval/image_recognition_eval.h"
#include "fuzz_target.h"

#include <opencv2/imgcodecs.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string images = [] {
        auto d = heft::fuzz::scratch() / "photos";
        std::filesystem::create_directories(d);
        cv::imwrite((d / "00001.jpg").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3)));
        return d.string();
    }();
    const std::string path = heft::fuzz::writeInput("truth.json", {reinterpret_cast<const char*>(data), size});
    heft::fuzz::expectCleanRefusal([&] { heft::loadImageTruth(path, images, {"bbdd_00001", "bbdd_00002"}); }, path);
    return 0;
}
