#pragma once
// Synthetic teaching output for the database benchmarks.
#include "core/teach/descriptor.h"
#include "core/teach/snapshot.h"

#include <opencv2/core.hpp>

#include <random>

namespace heft {

// A snapshot of n object features with SIFT-like whole-number descriptors.
inline Snapshot syntheticSnapshot(int number, int n, std::mt19937& rng) {
    Snapshot s;
    s.number = number, s.imageSize = {640, 480};
    s.descriptors.create(n, kSiftDescriptorSize, CV_32F);
    std::uniform_int_distribution<int> v(0, 60);
    std::uniform_real_distribution<float> p(-0.1f, 0.1f);
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < kSiftDescriptorSize; ++k) s.descriptors.at<float>(i, k) = float(v(rng));
        SnapshotFeature f;
        f.feature.left = cv::KeyPoint(100.f + i, 200.f, 3.f, 10.f);
        f.feature.right = f.feature.left;
        f.feature.xRight = 80.f + i;
        f.feature.position_m = Eigen::Vector3d(p(rng), p(rng), 0.7 + p(rng));
        f.trajectoryId = number * 1000 + i;
        f.label = FeatureLabel::Object;
        s.features.push_back(f);
    }
    return s;
}

}  // namespace heft
