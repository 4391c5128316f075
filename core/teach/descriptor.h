#pragma once
// SIFT descriptor distances (Euclidean, in the papers' units: OpenCV scales like Lowe, x 512).
#include <opencv2/core/hal/hal.hpp>

namespace heft {

constexpr int kSiftDescriptorSize = 128;

inline float descriptorDistanceSq(const float* a, const float* b) {
    return cv::hal::normL2Sqr_(a, b, kSiftDescriptorSize);
}

// A descriptor against one kept as SIFT's own bytes (the feature store's, the graph's).
inline float descriptorDistanceSq(const float* a, const unsigned char* b) {
    float sum = 0;
    for (int c = 0; c < kSiftDescriptorSize; ++c) sum += (a[c] - float(b[c])) * (a[c] - float(b[c]));
    return sum;
}

}  // namespace heft
