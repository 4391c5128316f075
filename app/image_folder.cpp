#include "app/image_folder.h"

#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>

namespace heft::app {

std::vector<std::filesystem::path> imagesIn(const std::string& dir, std::vector<SkippedEntry>& skipped) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw Error(dir + ": not a folder of images");
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        std::error_code typeError;
        if (!e.is_regular_file(typeError)) skipped.push_back({e.path().string(), "not a regular file"});
        else if (!cv::haveImageReader(e.path().string())) skipped.push_back({e.path().string(), "not an image OpenCV reads"});
        else out.push_back(e.path());
    }
    if (ec) throw Error(dir + ": cannot list the folder (" + ec.message() + ")");
    std::sort(out.begin(), out.end());
    if (out.empty()) throw Error(dir + ": no image that OpenCV reads");
    return out;
}

}  // namespace heft::app
