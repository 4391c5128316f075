#include "core/io/image_file.h"

#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

namespace heft {

cv::Mat readImageFile(const std::string& path, int flags) {
    std::error_code ec;
    auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) return {};
    if (!std::filesystem::is_regular_file(st)) throw Error(path + ": is not a regular file (a folder or a device?)");
    try {
        return cv::imread(path, flags);
    } catch (const cv::Exception& e) {
        throw Error(path + ": not a readable image (" + e.err + ")");
    } catch (const std::exception& e) {
        throw Error(path + ": not a readable image (" + e.what() + ")");
    }
}

}  // namespace heft
