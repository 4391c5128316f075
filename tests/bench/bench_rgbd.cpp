// Paper 2's training time: from an RGB-D capture to a usable object (extraction, mask, features,
// and the classifier rebuilt over 18 objects), against the paper's 7 s; and recognition of a scene.
//   heft_bench --benchmark_filter=Rgbd
#include "core/rgbd/rgbd_classifier.h"
#include "core/rgbd/rgbd_pipeline.h"
#include "hw/rgbd/rgbd_sim.h"

#include <benchmark/benchmark.h>

using namespace heft;

namespace {

struct Fixture {
    hw::sim::RgbdSimParams params;
    std::unique_ptr<hw::sim::RgbdSimulator> sim;
    std::vector<RgbdFrame> training;
    RgbdFrame scene;
    ExtractParams extract;
    RgbdFeatureParams features;
    Fixture() {
        sim = std::make_unique<hw::sim::RgbdSimulator>(params, 1);
        for (int m = 0; m < params.objects; ++m) training.push_back(frameOf(sim->capture(sim->trainingScene(m, 7u + m), 3u + m)));
        scene = frameOf(sim->capture(sim->clutteredScene(5, 11), 12));
    }
    static RgbdFrame frameOf(const hw::sim::RgbdCapture& c) { return c.frame(); }
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

// The 18th object joins 17 learned ones: its capture processed, the vocabularies and signatures rebuilt.
void BM_RgbdTrainOneObject(benchmark::State& state) {
    Fixture& f = fixture();
    std::vector<ObjectView> known;
    for (size_t m = 0; m + 1 < f.training.size(); ++m) {
        RgbdSegmentation s = segmentObjects(f.training[m], f.extract, f.features);
        known.push_back(s.segments[size_t(largestSegment(s))].view);
    }
    for (auto _ : state) {
        RgbdSegmentation s = segmentObjects(f.training.back(), f.extract, f.features);
        RgbdClassifier c(f.features);
        for (size_t m = 0; m < known.size(); ++m) c.addView("object " + std::to_string(m), known[m]);
        c.addView("new", s.segments[size_t(largestSegment(s))].view);
        c.build();
        benchmark::DoNotOptimize(c.names().size());
    }
}
BENCHMARK(BM_RgbdTrainOneObject)->Unit(benchmark::kMillisecond);

void BM_RgbdCapture(benchmark::State& state) {
    Fixture& f = fixture();
    auto placed = f.sim->trainingScene(0, 5);
    for (auto _ : state) benchmark::DoNotOptimize(f.sim->capture(placed, 9).cloud.xyz.size());
}
BENCHMARK(BM_RgbdCapture)->Unit(benchmark::kMillisecond);

void BM_RgbdRecognizeScene(benchmark::State& state) {
    Fixture& f = fixture();
    RgbdClassifier c(f.features);
    for (size_t m = 0; m < f.training.size(); ++m) {
        RgbdSegmentation s = segmentObjects(f.training[m], f.extract, f.features);
        c.addView("object " + std::to_string(m), s.segments[size_t(largestSegment(s))].view);
    }
    c.build();
    for (auto _ : state) {
        RgbdSegmentation s = segmentObjects(f.scene, f.extract, f.features);
        for (const auto& seg : s.segments)
            if (seg.problem.empty()) benchmark::DoNotOptimize(c.classify(seg.view, RgbdFeature::Fused).object);
    }
}
BENCHMARK(BM_RgbdRecognizeScene)->Unit(benchmark::kMillisecond);

}  // namespace
