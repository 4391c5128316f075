// Benchmarks of the stereo stage (Algorithm 1) and the simulated rig's renderer.
//   heft_bench                       all of them
//   heft_bench --benchmark_filter=Sift
#include "core/stereo_matcher.h"
#include "hw/sim/sim_rig.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <random>

using namespace heft;

namespace {

struct SimFrame {
    cv::Mat left, right;
    StereoCalibration calib;
    SimFrame() {
        auto rig = hw::sim::makeSimRig({});
        rig->arm().execute(rig->defaultMotion());
        auto f = rig->next();
        left = f->left, right = f->right, calib = rig->calibration();
    }
};

const SimFrame& frame() {
    static SimFrame f;
    return f;
}

// Arg 0: left then right, or both on two threads. Arg 1: OpenCV's own worker threads (0: its
// default, all cores; 1: none), since OpenCV's SIFT already spreads one image over the cores.
void BM_SiftPair(benchmark::State& state) {
    SiftParams p;
    p.parallel_pair = state.range(0) != 0;
    int previous = cv::getNumThreads();
    if (state.range(1) > 0) cv::setNumThreads(int(state.range(1)));
    SiftExtractor sift(p);
    for (auto _ : state) {
        ImageFeatures l, r;
        sift.extractPair(frame().left, frame().right, l, r);
        benchmark::DoNotOptimize(l.keypoints.data());
    }
    cv::setNumThreads(previous);
    state.SetLabel(std::string(p.parallel_pair ? "left and right in parallel" : "left then right") +
                   (state.range(1) > 0 ? ", OpenCV threads " + std::to_string(state.range(1)) : ", OpenCV threads default"));
}
BENCHMARK(BM_SiftPair)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StereoFrame(benchmark::State& state) {
    StereoParams sp;
    sp.mode = state.range(0) ? "improved" : "paper";
    StereoFeatureExtractor ex({}, sp, frame().calib);
    size_t n = 0;
    for (auto _ : state) n = ex.process(frame().left, frame().right).features.size();
    state.counters["stereo_features"] = double(n);
    state.SetLabel(sp.mode);
}
BENCHMARK(BM_StereoFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The matching stage alone on 1500 x 1500 features spread over a 640x480 pair.
void BM_MatchRowBuckets(benchmark::State& state) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> ux(0, 639), uy(0, 479), ua(0, 360);
    std::normal_distribution<float> g(0, 1);
    ImageFeatures l, r;
    for (int i = 0; i < 1500; ++i) {
        cv::Mat d(1, 128, CV_32F);
        for (int k = 0; k < 128; ++k) d.at<float>(k) = g(rng);
        d *= 512.0 / cv::norm(d);
        float x = ux(rng), y = uy(rng), a = ua(rng);
        l.keypoints.emplace_back(cv::Point2f(x, y), 4.f, a);
        l.descriptors.push_back(d);
        r.keypoints.emplace_back(cv::Point2f(std::max(0.f, x - 40), y), 4.f, a);
        r.descriptors.push_back(d);
    }
    StereoParams sp;
    sp.mode = state.range(0) ? "improved" : "paper";
    StereoMatcher m(sp, StereoCalibration::rectified({640, 480}, 500, 500, 319.5, 239.5, 0.12));
    for (auto _ : state) benchmark::DoNotOptimize(m.match(l, r).features.size());
    state.SetLabel(sp.mode + ", 1500 x 1500 features");
}
BENCHMARK(BM_MatchRowBuckets)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RenderStereoFrame(benchmark::State& state) {
    auto rig = hw::sim::makeSimRig({});
    rig->arm().execute(rig->defaultMotion());
    double t = 0;
    for (auto _ : state) {
        cv::Mat l, r;
        GroundTruth gt;
        rig->renderAt(t, l, r, &gt);
        t += 1.0 / 15;
    }
}
BENCHMARK(BM_RenderStereoFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
