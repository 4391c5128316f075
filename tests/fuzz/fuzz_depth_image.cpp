// Depth and disparity images as Heft reads them: a recording's ground truth (16-bit PNG labels and
// depth, GroundTruth::load), a TUM depth PNG and Middlebury's disparity PFM (OpenCV's decoders,
// then Heft's type and size checks). The first input byte picks the kind.
#include "core/ground_truth.h"
#include "core/io/image_file.h"
#include "fuzz_target.h"

#include <opencv2/imgcodecs.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    if (data[0] % 2 == 0) {
        const std::string png = heft::fuzz::writeInput("depth.png", bytes);
        heft::fuzz::expectCleanRefusal([&] { heft::GroundTruth::load(png, png); }, png);
    } else {
        const std::string pfm = heft::fuzz::writeInput("disp.pfm", bytes);
        heft::fuzz::expectCleanRefusal(
            [&] {
                cv::Mat d = heft::readImageFile(pfm, cv::IMREAD_UNCHANGED);
                if (!d.empty() && d.type() == CV_32FC1 && d.total() > 0) (void)cv::countNonZero(d == d);
            },
            "");
    }
    return 0;
}
