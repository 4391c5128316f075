// Benchmarks of the teaching stages: the trajectory tracker against many live trajectories, the
// arm database's ratio test, and a long session's memory.
//   heft_bench --benchmark_filter=Tracker
#include "core/teach/arm_database.h"
#include "core/teach/trajectory_tracker.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <fstream>
#include <random>

using namespace heft;

namespace {

cv::Mat randomDescriptors(int n, std::mt19937& rng) {
    cv::Mat d(n, kSiftDescriptorSize, CV_32F);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < d.cols; ++j) d.at<float>(i, j) = u(rng);
        cv::Mat row = d.row(i);
        row *= 512.0 / cv::norm(row);
    }
    return d;
}

// Features on the surfaces of a table-top scene seen from a metre: x in [-0.8, 0.8], y in
// [-0.6, 0.6], depth in [0.5, 2.5] m.
StereoFeatureSet randomScene(int n, std::mt19937& rng) {
    StereoFeatureSet s;
    std::uniform_real_distribution<double> x(-0.8, 0.8), y(-0.6, 0.6), z(0.5, 2.5), a(0, 360);
    for (int i = 0; i < n; ++i) {
        StereoFeature f;
        f.position_m = Eigen::Vector3d(x(rng), y(rng), z(rng));
        f.left = cv::KeyPoint(320, 240, 3, float(a(rng)));
        s.features.push_back(f);
    }
    s.descriptors = randomDescriptors(n, rng);
    return s;
}

// The same points a frame later: moved up to 3 mm, descriptors changed a little.
StereoFeatureSet redetect(const StereoFeatureSet& prev, int n, std::mt19937& rng) {
    StereoFeatureSet s;
    std::normal_distribution<double> noise(0, 0.002);
    std::normal_distribution<float> dn(0, 4);
    for (int i = 0; i < n; ++i) {
        StereoFeature f = prev.features[size_t(i)];
        f.position_m += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        s.features.push_back(f);
    }
    s.descriptors = prev.descriptors.rowRange(0, n).clone();
    for (int i = 0; i < s.descriptors.rows; ++i)
        for (int j = 0; j < s.descriptors.cols; ++j) s.descriptors.at<float>(i, j) += dn(rng);
    return s;
}

}  // namespace

// 20,000 live trajectories; each frame brings 1500 features, 1000 of them re-detections of
// existing points and 500 new ones. Compare with BM_StereoFrame (SIFT of a pair).
void BM_TrackerUpdate(benchmark::State& state) {
    std::mt19937 rng(1);
    TrackerParams p;  // the defaults: the grid's cell is the radius after max_unseen_s (11 cm)
    TrajectoryTracker tracker(p, 0.1);
    StereoFeatureSet population = randomScene(int(state.range(0)), rng);
    tracker.update(population, 0, 0.0);
    StereoFeatureSet fresh = randomScene(500, rng);
    StereoFeatureSet frame = redetect(population, 1000, rng);
    frame.features.insert(frame.features.end(), fresh.features.begin(), fresh.features.end());
    cv::vconcat(frame.descriptors, fresh.descriptors, frame.descriptors);
    int64_t f = 1;
    // Frames a millisecond apart, so that no trajectory retires during the benchmark and the
    // population stays at 20,000 (each search still covers the 27 cells around the feature).
    for (auto _ : state) {
        tracker.update(frame, f, double(f) * 1e-3);
        ++f;
    }
    state.counters["live_trajectories"] = double(tracker.size());
    state.counters["features_per_frame"] = double(frame.features.size());
}
BENCHMARK(BM_TrackerUpdate)->Arg(20000)->Unit(benchmark::kMillisecond);

namespace {
double residentMiB() {
    std::ifstream statm("/proc/self/statm");
    double pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * 4096.0 / (1024.0 * 1024.0);
}
}  // namespace

// Ten minutes at 15 Hz (9000 frames): a static scene re-detected with noise, plus a stream of
// features seen once. Live trajectories and resident memory after the first minute and at the
// end show whether memory stays flat.
void BM_TrackerTenMinuteSession(benchmark::State& state) {
    for (auto _ : state) {
        std::mt19937 rng(2);
        TrackerParams p;
        TrajectoryTracker tracker(p, 0.1);
        StereoFeatureSet scene = randomScene(1000, rng);
        double liveAtOneMinute = 0, rssAtOneMinute = 0;
        size_t most = 0;
        for (int f = 0; f < 9000; ++f) {
            StereoFeatureSet frame = redetect(scene, 1000, rng);
            StereoFeatureSet once = randomScene(300, rng);
            frame.features.insert(frame.features.end(), once.features.begin(), once.features.end());
            cv::vconcat(frame.descriptors, once.descriptors, frame.descriptors);
            tracker.update(frame, f, f / 15.0);
            most = std::max(most, tracker.size());
            if (f == 900) liveAtOneMinute = double(tracker.size()), rssAtOneMinute = residentMiB();
        }
        state.counters["live_at_1min"] = liveAtOneMinute;
        state.counters["live_at_10min"] = double(tracker.size());
        state.counters["live_max"] = double(most);
        state.counters["rss_MiB_at_1min"] = rssAtOneMinute;
        state.counters["rss_MiB_at_10min"] = residentMiB();
    }
}
BENCHMARK(BM_TrackerTenMinuteSession)->Iterations(1)->Unit(benchmark::kSecond);

// Lowe's ratio test of a 50-feature snapshot against arm databases of growing size.
void BM_ArmDatabaseMatch(benchmark::State& state) {
    std::mt19937 rng(3);
    ArmDatabase arm(randomDescriptors(int(state.range(0)), rng), {});
    cv::Mat queries = randomDescriptors(50, rng);
    for (auto _ : state) benchmark::DoNotOptimize(arm.match(queries));
}
BENCHMARK(BM_ArmDatabaseMatch)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
