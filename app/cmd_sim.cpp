// sim-record and demo: sessions on the simulated rig.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/error.h"
#include "core/eval/scorer.h"
#include "hw/recording.h"
#include "hw/session/frame_loop.h"
#include "hw/sim/sim_session.h"

#include <chrono>
#include <cstdio>
#include <iostream>

namespace heft::app {

namespace {

std::unique_ptr<hw::sim::SimRig> startRig(const hw::Settings& settings) {
    auto rig = hw::sim::makeSimRig(settings.sim);
    rig->arm().execute(rig->defaultMotion());
    return rig;
}

}  // namespace

int runSimRecord(int argc, char** argv) {
    Args args = argsFor("sim-record", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    int frames = args.getInt("frames", 0);
    if (frames <= 0) throw Error("--frames must be a positive number of frames");
    std::string out = args.require("out");
    auto rig = startRig(settings);
    hw::RecordingWriter writer(out, rig->calibration(), hw::sim::recordingMetaFor(*rig, rig.get()), rig->surfaces());
    auto t0 = std::chrono::steady_clock::now();
    hw::FrameLoopHooks hooks;
    hooks.onFrame = [&](StereoFrame& frame) {
        writer.write(frame, rig->groundTruth());
        progress("sim-record: frame " + std::to_string(writer.framesWritten()) + "/" + std::to_string(frames));
    };
    // Exactly --frames frames: the rig keeps rendering once its arm has stopped.
    hw::runFrameLoop(*rig, rig.get(), nullptr, false, {frames, false}, hooks);
    progressDone();
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "recorded " << frames << " frames (" << frames / settings.sim.frame_rate_hz << " s of session) to "
              << out << " in " << s << " s\n";
    return 0;
}

int runDemo(int argc, char** argv) {
    Args args = argsFor("demo", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    int frames = args.getInt("frames", 30);
    if (frames <= 0) throw Error("--frames must be positive");
    auto rig = startRig(settings);
    std::cout << "Heft demo: " << rig->description() << "\n"
              << "  " << settings.sim.width << "x" << settings.sim.height << " at " << settings.sim.frame_rate_hz
              << " Hz, baseline " << settings.sim.baseline_m << " m, focal " << settings.sim.focal_px
              << " px; the arm moves the object along a " << rig->scene().pathSide << " m square at "
              << settings.sim.arm_speed_mps << " m/s\n"
              << "  stereo matching: " << settings.stereo.mode << " mode\n\n";
    StereoFeatureExtractor extractor(settings.sift, settings.stereo, rig->calibration());
    eval::StereoScore total;
    double renderMs = 0, siftMs = 0, matchMs = 0;
    nlohmann::json perFrame = nlohmann::json::array();
    for (int i = 0; i < frames; ++i) {
        auto t0 = std::chrono::steady_clock::now();
        auto frame = rig->next();
        double r = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        StereoFeatureSet set = extractor.process(frame->left, frame->right);
        auto score = eval::Scorer::scoreStereo(set, *rig->groundTruth(), rig->calibration());
        total.add(score);
        renderMs += r, siftMs += set.sift_ms, matchMs += set.match_ms;
        const auto& g = frame->arm->position_m;
        char line[256];
        std::snprintf(line, sizeof line,
                      "frame %3lld  t=%5.2f s  gripper (%+.3f %+.3f %+.3f) m  SIFT %4zu/%4zu  stereo %4zu  "
                      "incorrect %2zu",
                      static_cast<long long>(frame->index), frame->time_s, g.x(), g.y(), g.z(), set.leftCount,
                      set.rightCount, set.features.size(), score.incorrect);
        std::cout << line << '\n';
        perFrame.push_back({{"index", frame->index}, {"time_s", frame->time_s}, {"features", set.features.size()},
                            {"incorrect", score.incorrect}});
    }
    double n = frames;
    std::printf("\nsummary: %d frames, %.0f stereo features per frame, incorrect correspondences %.2f%%, mean depth "
                "error %.2f%% of depth\n         per frame: render %.1f ms, SIFT pair %.1f ms, matching %.1f ms\n",
                frames, total.features / n, 100 * total.incorrectRate(), 100 * total.meanRelativeDepthError(),
                renderMs / n, siftMs / n, matchMs / n);
    if (args.has("json")) {
        nlohmann::json doc = {{"frames", frames},
                              {"features_per_frame", total.features / n},
                              {"incorrect_rate", total.incorrectRate()},
                              {"mean_relative_depth_error", total.meanRelativeDepthError()},
                              {"timings_ms", {{"render", renderMs / n}, {"sift_pair", siftMs / n}, {"match", matchMs / n}}},
                              {"per_frame", perFrame}};
        writeJson(doc, args.require("json"));
    }
    return 0;
}

}  // namespace heft::app
