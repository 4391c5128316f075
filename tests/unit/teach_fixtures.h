#pragma once
// Hand-made stereo features and descriptors for the teaching stages' unit tests.
#include "core/stereo_matcher.h"
#include "core/teach/descriptor.h"

#include <opencv2/core.hpp>

#include <random>

namespace heft::test {

// A SIFT-like descriptor: unit length x 512, seeded.
inline cv::Mat randomDescriptor(unsigned seed) {
    cv::Mat d(1, kSiftDescriptorSize, CV_32F);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int i = 0; i < d.cols; ++i) d.at<float>(i) = u(rng);
    d *= 512.0 / cv::norm(d);
    return d;
}

// `base` moved by exactly `distance` along a random direction orthogonal to nothing in
// particular: a descriptor at a known Euclidean distance.
inline cv::Mat descriptorAt(const cv::Mat& base, float distance, unsigned seed) {
    cv::Mat dir = randomDescriptor(seed) - base;
    dir *= distance / cv::norm(dir);
    return base + dir;
}

struct FeatureSpec {
    Eigen::Vector3d position_m;
    float angle_deg;
    cv::Mat descriptor;
};

inline StereoFeatureSet featureSet(const std::vector<FeatureSpec>& specs) {
    StereoFeatureSet s;
    for (const auto& spec : specs) {
        StereoFeature f;
        f.position_m = spec.position_m;
        f.left = cv::KeyPoint(320.f, 240.f, 4.f, spec.angle_deg);
        f.right = f.left;
        f.xRight = 300.f;
        s.features.push_back(f);
        s.descriptors.push_back(spec.descriptor);
    }
    if (s.descriptors.empty()) s.descriptors = cv::Mat(0, kSiftDescriptorSize, CV_32F);
    return s;
}

}  // namespace heft::test
