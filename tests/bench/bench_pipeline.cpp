// The teaching pipeline against the camera's rate (issue 21): the first 90 frames of the simulated
// teaching motion at the rig's own 15 Hz, rendered once, then
//   BM_BareSiftOnSessionFrames  OpenCV SIFT on both images of each frame, left and right as two
//                               parallel tasks: the floor any pipeline on the same pixels stands on
//   BM_TeachPipeline/0|1        arm training through the TeachingEngine (paper / improved stereo
//                               mode), as fast as it goes
//   BM_TeachLive/0|1            the same frames delivered at 15 Hz in real time, as a camera would:
//                               what the engine cannot take in time is dropped (oldest first)
// Counters: fps (frames per second of wall time; for TeachLive, frames processed), dropped, and
// each stage's mean milliseconds. The figure is the ratio of TeachPipeline's fps to BareSift's.
//   heft_bench --benchmark_filter='BareSift|TeachPipeline|TeachLive'
#include "core/sift_features.h"
#include "core/teach/engine_runner.h"
#include "hw/settings.h"
#include "hw/sim/sim_rig.h"
#include "hw/sim/sim_session.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>
#include <vector>

using namespace heft;

namespace {

constexpr int kFrames = 90;

struct SessionFrames {
    std::vector<StereoFrame> frames;
    SessionSetup setup;
    SessionFrames() {
        hw::Settings settings;
        auto rig = hw::sim::makeSimRig(settings.sim);  // sim.frame_rate_hz: the rig's native 15 Hz
        hw::MotionCommand motion = rig->defaultMotion();
        rig->arm().execute(motion);
        setup = hw::sim::sessionSetupFor(*rig, motion, SessionKind::ArmTraining, nullptr);
        for (int k = 0; k < kFrames; ++k)
            if (auto f = rig->next()) frames.push_back(std::move(*f));
    }
};

const SessionFrames& session() {
    static SessionFrames s;
    return s;
}

TeachParams teachParams(bool improved) {
    hw::Settings settings;
    settings.stereo.mode = improved ? "improved" : "paper";
    return settings.teach();
}

void reportStages(benchmark::State& state, const StageTimings& sum, int64_t frames) {
    if (frames == 0) return;
    state.counters["sift_ms"] = sum.sift_ms / double(frames);
    state.counters["match_ms"] = sum.match_ms / double(frames);
    state.counters["track_ms"] = sum.track_ms / double(frames);
    state.counters["snapshot_ms"] = sum.snapshot_ms / double(frames);
    state.counters["total_ms"] = sum.total_ms / double(frames);
}

void add(StageTimings& sum, const StageTimings& t) {
    sum.sift_ms += t.sift_ms, sum.match_ms += t.match_ms, sum.track_ms += t.track_ms;
    sum.snapshot_ms += t.snapshot_ms, sum.total_ms += t.total_ms;
}

// Runs fn on a thread of its own, as the product runs the engine (EngineRunner, the window's
// engine thread). Measured here: on this benchmark's main thread, after the rig has rendered,
// OpenCV's parallel_for_ over the two images ran one task after the other (7.3 fps instead of
// 14.1 for bare SIFT): a main-thread figure would not be the product's.
template <class Fn>
void onWorkerThread(Fn&& fn) {
    std::thread worker(std::forward<Fn>(fn));
    worker.join();
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_BareSiftOnSessionFrames(benchmark::State& state) {
    const auto& s = session();
    SiftParams params = hw::Settings().sift;
    params.parallel_pair = true;
    SiftExtractor sift(params);
    double seconds = 0;
    int64_t frames = 0;
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        onWorkerThread([&] {
            for (const auto& f : s.frames) {
                ImageFeatures l, r;
                sift.extractPair(f.left, f.right, l, r);
                benchmark::DoNotOptimize(l.keypoints.data());
            }
        });
        seconds += secondsSince(t0), frames += int64_t(s.frames.size());
    }
    state.counters["fps"] = double(frames) / seconds;
}
BENCHMARK(BM_BareSiftOnSessionFrames)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_TeachPipeline(benchmark::State& state) {
    const auto& s = session();
    const TeachParams params = teachParams(state.range(0) != 0);
    double seconds = 0;
    int64_t frames = 0;
    StageTimings sum;
    for (auto _ : state) {
        TeachingEngine engine(params, s.setup);
        auto t0 = std::chrono::steady_clock::now();
        onWorkerThread([&] {
            for (const auto& f : s.frames) add(sum, engine.process(f)->timings);
        });
        seconds += secondsSince(t0), frames += int64_t(s.frames.size());
    }
    state.counters["fps"] = double(frames) / seconds;
    reportStages(state, sum, frames);
    state.SetLabel(params.stereo.mode);
}
BENCHMARK(BM_TeachPipeline)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_TeachLive(benchmark::State& state) {
    const auto& s = session();
    const TeachParams params = teachParams(state.range(0) != 0);
    const double rate_hz = s.setup.frameRate_hz;
    int64_t processed = 0, dropped = 0;
    double seconds = 0;
    StageTimings sum;
    for (auto _ : state) {
        TeachingEngine engine(params, s.setup);
        EngineRunner runner(engine, 2, [&](std::shared_ptr<const FrameResult> r) { add(sum, r->timings); });
        auto t0 = std::chrono::steady_clock::now();
        for (size_t k = 0; k < s.frames.size(); ++k) {
            std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                   std::chrono::duration<double>(double(k) / rate_hz)));
            runner.pushDroppingOldest(s.frames[k]);
        }
        runner.finish();
        runner.wait();
        seconds += secondsSince(t0), processed += runner.processed(), dropped += runner.dropped();
    }
    state.counters["fps"] = double(processed) / seconds;
    state.counters["dropped"] = double(dropped);
    state.counters["source_hz"] = rate_hz;
    reportStages(state, sum, processed);
    state.SetLabel(params.stereo.mode);
}
BENCHMARK(BM_TeachLive)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
