#include "core/ground_truth.h"
#include "core/io/image_file.h"

#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>

namespace heft {

namespace {
constexpr std::array<const char*, 7> kClassNames = {"background", "table",      "arm",   "gripper",
                                                    "held_object", "distractor", "marker"};
}

const char* surfaceClassName(SurfaceClass c) { return kClassNames.at(static_cast<size_t>(c)); }

SurfaceClass surfaceClassFromName(const std::string& name) {
    for (size_t i = 0; i < kClassNames.size(); ++i)
        if (name == kClassNames[i]) return static_cast<SurfaceClass>(i);
    throw Error("unknown surface class '" + name + "'");
}

void GroundTruth::save(const std::string& labelsPath, const std::string& depthPath) const {
    cv::Mat depth16(depth_.size(), CV_16UC1);
    for (int y = 0; y < depth_.rows; ++y) {
        const float* src = depth_.ptr<float>(y);
        uint16_t* dst = depth16.ptr<uint16_t>(y);
        for (int x = 0; x < depth_.cols; ++x) {
            double units = std::round(src[x] / kDepthUnit_m);
            dst[x] = units <= 0 || units > 65535 ? 0 : static_cast<uint16_t>(units);
        }
    }
    if (!cv::imwrite(labelsPath, labels_)) throw Error("cannot write " + labelsPath);
    if (!cv::imwrite(depthPath, depth16)) throw Error("cannot write " + depthPath);
}

GroundTruth GroundTruth::load(const std::string& labelsPath, const std::string& depthPath) {
    cv::Mat labels = readImageFile(labelsPath, cv::IMREAD_UNCHANGED);
    if (labels.empty() || labels.type() != CV_16UC1)
        throw Error(labelsPath + ": missing or not a 16-bit single-channel label image");
    cv::Mat depth16 = readImageFile(depthPath, cv::IMREAD_UNCHANGED);
    if (depth16.empty() || depth16.type() != CV_16UC1)
        throw Error(depthPath + ": missing or not a 16-bit single-channel depth image");
    if (depth16.size() != labels.size())
        throw Error(depthPath + ": size differs from its label image " + labelsPath);
    cv::Mat depth;
    depth16.convertTo(depth, CV_32F, kDepthUnit_m);
    return GroundTruth(labels, depth);
}

}  // namespace heft
