#pragma once
// Synthetic teaching output for the database benchmarks.
#include "core/teach/descriptor.h"
#include "core/db/object_database.h"
#include "core/db/records.h"
#include "core/teach/snapshot.h"

#include <benchmark/benchmark.h>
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

// A database of `objects` taught objects, `snapshots` of `features` each, as an import takes it.
inline db::DatabaseContents syntheticContents(int objects, int snapshots, int features, unsigned seed) {
    std::mt19937 rng(seed);
    db::DatabaseContents c;
    for (int o = 0; o < objects; ++o) {
        db::SessionRecord s;
        s.kind = db::SessionKind::ObjectTeaching, s.object = "object " + std::to_string(o);
        s.started = s.ended = "2026-01-01T00:00:00Z", s.parameters = "{}";
        for (int i = 0; i < snapshots; ++i) s.snapshots.push_back(syntheticSnapshot(i, features, rng));
        c.sessions.push_back(std::move(s));
    }
    return c;
}

// Every object feature of `database` loaded once per iteration, as recognition loads them; the
// rows loaded go into the "features" counter.
inline void loadObjectFeatures(benchmark::State& state, const db::ObjectDatabase& database) {
    size_t rows = 0;
    for (auto _ : state) {
        db::ObjectFeatureSet set = database.objectFeatures();
        rows = size_t(set.descriptors.rows);
        benchmark::DoNotOptimize(set.descriptors.data);
    }
    state.counters["features"] = double(rows);
}

}  // namespace heft
