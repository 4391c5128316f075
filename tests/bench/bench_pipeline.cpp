// The teaching pipeline against the camera's rate (issue 21): the first 90 frames of the simulated
// teaching motion at the rig's own 15 Hz, rendered once, then
//   BM_BareSiftOnSessionFrames/0|1  OpenCV SIFT on both images of each frame, left and right as two
//                               parallel tasks, on the whole images (0) or on the regions the
//                               engine detects in (1, region.mode=gripper): the floor any pipeline
//                               on the same pixels stands on
//   BM_TeachPipeline/M/R        arm training through the TeachingEngine, stereo mode M (0 paper,
//                               1 improved), region R (0 the whole image as the paper, 1 around the
//                               gripper, the default), as fast as it goes
//   BM_TeachPipelineOverBareSift/M/R  both on every frame, one right after the other: the ratio
//                               of throughputs measured on the same machine state (counter ratio)
//   BM_TeachLive/M/R            the same frames delivered at 15 Hz in real time, as a camera would:
//                               what the engine cannot take in time is dropped (oldest first)
// Counters: fps (frames per second of wall time; for TeachLive, frames processed), dropped, and
// each stage's mean milliseconds. The figure is the ratio of TeachPipeline's fps to BareSift's on
// the same pixels (R to R).
//   heft_bench --benchmark_filter='BareSift|TeachPipeline|TeachLive'
#include "core/sift_features.h"
#include "core/teach/feature_region.h"
#include "core/teach/engine_runner.h"
#include "hw/settings.h"
#include "hw/sim/sim_rig.h"
#include "hw/sim/sim_session.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <optional>
#include <string>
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

TeachParams teachParams(const benchmark::State& state) {
    hw::Settings settings;
    settings.stereo.mode = state.range(0) != 0 ? "improved" : "paper";
    settings.region.mode = state.range(1) != 0 ? "gripper" : "image";
    return settings.teach();
}

std::string label(const TeachParams& p) { return p.stereo.mode + ", " + (p.region.gripper() ? "gripper region" : "whole image"); }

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

// The regions the engine detects in for frame f (from its reported gripper position), or none
// (whole images) when `gripper` is false or the frame has no arm pose.
std::optional<StereoRegions> regionsOf(const SessionFrames& s, const StereoFrame& f, bool gripper) {
    if (!gripper || !f.arm) return std::nullopt;
    return gripperRegions(hw::Settings().region, s.setup.calibration, *s.setup.worldFromCamera, f.arm->position_m,
                          s.setup.commandedSpeed_mps);
}

// Bare OpenCV SIFT on both images of a frame as two parallel tasks: the floor.
void bareSiftPair(const SiftExtractor& sift, const StereoFrame& f, const std::optional<StereoRegions>& rg,
                  double* leftMs = nullptr, double* rightMs = nullptr) {
    ImageFeatures l, r;
    sift.extractPair(f.left, f.right, l, r, leftMs, rightMs, rg ? &rg->left : nullptr, rg ? &rg->right : nullptr);
    benchmark::DoNotOptimize(l.keypoints.data());
}

SiftExtractor bareSift() {
    SiftParams params = hw::Settings().sift;
    params.parallel_pair = true;
    return SiftExtractor(params);
}

void BM_BareSiftOnSessionFrames(benchmark::State& state) {
    const auto& s = session();
    const SiftExtractor sift = bareSift();
    const bool regions = state.range(0) != 0;
    std::vector<std::optional<StereoRegions>> regionOf;
    double pixels = 0;
    for (const auto& f : s.frames) {
        regionOf.push_back(regionsOf(s, f, regions));
        pixels += regionOf.back() ? double(regionOf.back()->left.area() + regionOf.back()->right.area())
                                  : 2.0 * f.left.cols * f.left.rows;
    }
    double seconds = 0, leftMs = 0, rightMs = 0;
    int64_t frames = 0;
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        onWorkerThread([&] {
            for (size_t k = 0; k < s.frames.size(); ++k) {
                double lm = 0, rm = 0;
                bareSiftPair(sift, s.frames[k], regionOf[k], &lm, &rm);
                leftMs += lm, rightMs += rm;
            }
        });
        seconds += secondsSince(t0), frames += int64_t(s.frames.size());
    }
    state.counters["fps"] = double(frames) / seconds;
    // Each image's SIFT time: the pair takes as long as the slower one, the other core waits.
    state.counters["sift_left_ms"] = leftMs / double(frames);
    state.counters["sift_right_ms"] = rightMs / double(frames);
    state.counters["pixels_per_frame"] = pixels / double(s.frames.size());
    state.SetLabel(regions ? "gripper regions" : "whole images");
}
BENCHMARK(BM_BareSiftOnSessionFrames)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_TeachPipeline(benchmark::State& state) {
    const auto& s = session();
    const TeachParams params = teachParams(state);
    double seconds = 0, pixels = 0;
    int64_t frames = 0;
    StageTimings sum;
    for (auto _ : state) {
        TeachingEngine engine(params, s.setup);
        auto t0 = std::chrono::steady_clock::now();
        onWorkerThread([&] {
            for (const auto& f : s.frames) {
                auto r = engine.process(f);
                add(sum, r->timings);
                pixels += r->regions ? double(r->regions->left.area() + r->regions->right.area()) : 2.0 * f.left.cols * f.left.rows;
            }
        });
        seconds += secondsSince(t0), frames += int64_t(s.frames.size());
    }
    state.counters["fps"] = double(frames) / seconds;
    state.counters["pixels_per_frame"] = pixels / double(frames);  // the same as BareSift's: the same regions
    reportStages(state, sum, frames);
    state.SetLabel(label(params));
}
BENCHMARK(BM_TeachPipeline)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// The ratio itself, robust to a VM whose speed drifts within a run: every frame goes through bare
// SIFT (on the regions the engine uses) and through the engine, one right after the other (which
// first alternates from frame to frame), so both see the same machine.
void BM_TeachPipelineOverBareSift(benchmark::State& state) {
    const auto& s = session();
    const TeachParams params = teachParams(state);
    const SiftExtractor sift = bareSift();
    double bare_s = 0, pipeline_s = 0;
    int64_t frames = 0;
    for (auto _ : state) {
        TeachingEngine engine(params, s.setup);
        onWorkerThread([&] {
            for (size_t k = 0; k < s.frames.size(); ++k) {
                const auto& f = s.frames[k];
                auto bare = [&] {
                    const auto regions = regionsOf(s, f, params.region.gripper());
                    auto t0 = std::chrono::steady_clock::now();
                    bareSiftPair(sift, f, regions);
                    bare_s += secondsSince(t0);
                };
                auto pipeline = [&] {
                    auto t0 = std::chrono::steady_clock::now();
                    benchmark::DoNotOptimize(engine.process(f).get());
                    pipeline_s += secondsSince(t0);
                };
                if (k % 2 == 0) bare(), pipeline();
                else pipeline(), bare();
            }
        });
        frames += int64_t(s.frames.size());
    }
    state.counters["bare_sift_fps"] = double(frames) / bare_s;
    state.counters["pipeline_fps"] = double(frames) / pipeline_s;
    state.counters["ratio"] = bare_s / pipeline_s;  // the pipeline's throughput over bare SIFT's
    state.SetLabel(label(params));
}
BENCHMARK(BM_TeachPipelineOverBareSift)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_TeachLive(benchmark::State& state) {
    const auto& s = session();
    const TeachParams params = teachParams(state);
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
    state.SetLabel(label(params));
}
BENCHMARK(BM_TeachLive)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
