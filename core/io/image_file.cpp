#include "core/io/image_file.h"

#include "core/error.h"
#include "core/io/jpeg_check.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

namespace heft {

namespace {

// OpenCV decodes a JPEG cut short or with garbage in its scan as a whole image with grey in
// place of what is missing; such a file is refused here, before anyone learns or scores it.
void refuseDamagedJpeg(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char head[3] = {};
    if (!in.read(reinterpret_cast<char*>(head), 3) || !looksLikeJpeg(head, 3)) return;
    in.seekg(0);
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string damage = jpegDamage(bytes.data(), bytes.size());
    if (!damage.empty())
        throw Error(path + ": the JPEG is damaged (" + damage +
                    "): OpenCV would fill what is missing with grey; use an undamaged copy of the image");
}

}  // namespace

cv::Mat readImageFile(const std::string& path, int flags) {
    std::error_code ec;
    auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) return {};
    if (!std::filesystem::is_regular_file(st)) throw Error(path + ": is not a regular file (a folder or a device?)");
    refuseDamagedJpeg(path);
    try {
        return cv::imread(path, flags);
    } catch (const cv::Exception& e) {
        throw Error(path + ": not a readable image (" + e.err + ")");
    } catch (const std::exception& e) {
        throw Error(path + ": not a readable image (" + e.what() + ")");
    }
}

}  // namespace heft
