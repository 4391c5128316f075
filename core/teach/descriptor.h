#pragma once
// SIFT descriptor distances (Euclidean, in the papers' units: OpenCV scales like Lowe, x 512).
#include <opencv2/core/hal/hal.hpp>

namespace heft {

constexpr int kSiftDescriptorSize = 128;

inline float descriptorDistanceSq(const float* a, const float* b) {
    return cv::hal::normL2Sqr_(a, b, kSiftDescriptorSize);
}

}  // namespace heft
