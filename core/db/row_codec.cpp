#include "core/db/row_codec.h"

#include "core/error.h"
#include "core/io/json_text.h"
#include "core/teach/descriptor.h"

#include <opencv2/imgcodecs.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

namespace heft::db::rows {

int flagsOf(const SnapshotFeature& f) {
    return (f.inWorkspace ? kInWorkspace : 0) | (f.armMatch ? kArmMatch : 0) | (f.armShape ? kArmShape : 0) |
           (f.onArmTrajectory ? kOnArmTrajectory : 0) | (f.pathKept ? kPathKept : 0) |
           (f.refinedAway ? kRefinedAway : 0) | (f.operatorSet ? kOperatorSet : 0) |
           (f.pathByGripper ? kPathByGripper : 0);
}

void setFlags(SnapshotFeature& f, int flags) {
    f.inWorkspace = flags & kInWorkspace, f.armMatch = flags & kArmMatch, f.armShape = flags & kArmShape;
    f.onArmTrajectory = flags & kOnArmTrajectory, f.pathKept = flags & kPathKept, f.refinedAway = flags & kRefinedAway;
    f.operatorSet = flags & kOperatorSet, f.pathByGripper = flags & kPathByGripper;
}

// OpenCV's SIFT descriptors are whole numbers in [0, 255]: stored as bytes when they are, which
// is lossless and a quarter of the size; anything else is stored as float32.
std::vector<uint8_t> encodeDescriptor(const float* d, int n) {
    bool bytes = true;
    for (int i = 0; i < n && bytes; ++i) bytes = d[i] >= 0 && d[i] <= 255 && d[i] == std::floor(d[i]);
    if (bytes) {
        std::vector<uint8_t> out(static_cast<size_t>(n));
        for (int i = 0; i < n; ++i) out[size_t(i)] = uint8_t(d[i]);
        return out;
    }
    std::vector<uint8_t> out(size_t(n) * 4);
    std::memcpy(out.data(), d, out.size());
    return out;
}

void decodeDescriptor(const void* blob, size_t bytes, int n, float* out) {
    if (bytes == size_t(n)) {
        const auto* b = static_cast<const uint8_t*>(blob);
        for (int i = 0; i < n; ++i) out[i] = float(b[i]);
    } else {
        std::memcpy(out, blob, size_t(n) * 4);
    }
}

std::vector<uint8_t> png(const cv::Mat& image, const std::string& what) {
    std::vector<uint8_t> out;
    bool ok = false;
    if (!image.empty()) {
        try {
            ok = cv::imencode(".png", image, out);
        } catch (const cv::Exception&) {
            ok = false;  // an image PNG cannot hold (depth, channels): said below, in Heft's words
        }
    }
    if (!ok && image.empty()) throw Error(what + " has no pixels");
    if (!ok)
        throw Error(what + " cannot be encoded as PNG (" + std::to_string(image.cols) + "x" +
                    std::to_string(image.rows) + ", " + std::to_string(image.channels()) + " channels)");
    return out;
}

// A descriptor as stored: descriptor_len values in as many bytes (uint8) or four times as many
// (float32).
bool descriptorBlobFits(int n, size_t bytes) {
    return n == kSiftDescriptorSize && (bytes == size_t(n) || bytes == size_t(n) * 4);
}

// One that does not, named with what it holds and what Heft reads.
[[noreturn]] void throwDescriptorBlob(const std::string& where, int n, size_t bytes) {
    if (n != kSiftDescriptorSize)
        throw Error(where + " has a descriptor of " + std::to_string(n) + " values; Heft uses " +
                    std::to_string(kSiftDescriptorSize) + "-value SIFT descriptors (run heft db check)");
    if (bytes != size_t(n) && bytes != size_t(n) * 4)
        throw Error(where + " has a descriptor blob of " + std::to_string(bytes) + " bytes; Heft stores a " +
                    std::to_string(n) + "-value descriptor in " + std::to_string(n) + " bytes (uint8) or " +
                    std::to_string(4 * n) + " bytes (float32) (run heft db check)");
    throw Error(where + ": its descriptor does not fit");  // not reached: descriptorBlobFits was false
}

cv::Mat unpng(const void* data, size_t bytes, int flags) {
    if (!data || bytes == 0) return {};
    cv::Mat buf(1, int(bytes), CV_8U, const_cast<void*>(data));
    return cv::imdecode(buf, flags);
}

std::string classesJson(const std::map<int, LabelClass>& classes) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [v, c] : classes) j[std::to_string(v)] = {{"kind", c.kind}, {"object", c.object}};
    return jsonText(j);
}

std::map<int, LabelClass> classesFromJson(const std::string& text) {
    std::map<int, LabelClass> out;
    auto j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object()) return out;
    for (auto it = j.begin(); it != j.end(); ++it)
        out[std::stoi(it.key())] = {it->value("kind", ""), it->value("object", "")};
    return out;
}

}  // namespace heft::db::rows
