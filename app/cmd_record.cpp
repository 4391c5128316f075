// record and track-eval: any source into a recording folder, and the tracker over any source.
#include "app/arm_motion.h"
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "hw/session/session_rig.h"
#include "app/json_file.h"
#include "app/cli_session.h"
#include "core/error.h"
#include "core/teach/trajectory_tracker.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/recording.h"
#include "hw/session/frame_loop.h"
#include "hw/sim/sim_rig.h"
#include "hw/sim/sim_session.h"
#include "hw/source_spec.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

namespace heft::app {

namespace {

hw::SourceOptions sourceOptions(const Args& args) {
    hw::SourceOptions o;
    o.calib = args.get("calib", "");
    o.frameRate_hz = args.getDouble("fps", 15.0, 0.1, 1000, "Hz");
    if (args.has("camera-size")) {
        std::string s = args.require("camera-size");
        auto x = s.find('x');
        try {
            if (x == std::string::npos) throw std::invalid_argument("no x");
            o.width = std::stoi(s.substr(0, x)), o.height = std::stoi(s.substr(x + 1));
        } catch (const std::exception&) {
            throw Error("--camera-size: '" + s + "' is not WIDTHxHEIGHT");
        }
        if (o.width <= 0 || o.height <= 0) throw Error("--camera-size: '" + s + "' must be positive");
    }
    o.cameraFps = args.getDouble("camera-fps", 0);
    return o;
}

}  // namespace

int runRecord(int argc, char** argv) {
    Args args = argsFor("record", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string spec = args.get("source", "sim"), out = args.require("out");
    int maxFrames = args.getInt("frames", 0);
    if (maxFrames < 0) throw Error("--frames must not be negative");
    if (spec == "sim") {
        // The rig exactly as `heft teach` / `heft train-arm` would run it, so the replay can match.
        settings.sim = hw::sessionRig(settings.sim, args.has("arm-training") ? SessionKind::ArmTraining : SessionKind::ObjectTeaching,
                                      args.has("native-rate"), settings.snapshot);
    } else if (args.has("arm-training") || args.has("native-rate")) {
        throw Error("--arm-training and --native-rate apply to --source sim only");
    }
    hw::OpenedSource opened = hw::openSource(spec, settings, sourceOptions(args));
    hw::StereoSource& src = *opened.source;
    hw::RecordingMeta meta = hw::sim::recordingMetaFor(src, opened.rig);
    // A real arm beside the source: its pose at each frame's capture time, and optionally the
    // square it runs while the cameras record (the teaching motion, replayed by `heft teach`).
    std::unique_ptr<hw::Arm> arm;
    std::optional<hw::MotionCommand> motion;
    if (args.has("arm")) {
        if (opened.rig) throw Error("--arm: the simulated rig has its own arm; --arm goes with real sources");
        arm = hw::connectArm(args.require("arm"), settings.driver);
        motion = motionFromArgs(args, settings, *arm);
        meta.workspace = arm->limits().workspace_m;
        if (motion) meta.armSpeed_mps = motion->speed_mps;
    } else if (args.has("square") || args.has("centre")) {
        throw Error("--square needs --arm (the arm that runs it)");
    }
    hw::RecordingWriter writer(out, src.calibration(), meta, src.surfaces());
    installInterruptHandler();
    if (motion) arm->execute(*motion);  // refused before anything moves when it breaks a limit
    auto t0 = std::chrono::steady_clock::now();
    hw::FrameLoopHooks hooks;
    hooks.stopRequested = [] { return interrupted(); };
    hooks.onFrame = [&](StereoFrame& frame) {
        writer.write(frame, src.groundTruth());
        progress("record: frame " + std::to_string(writer.framesWritten()));
    };
    hw::FrameLoopResult loop = hw::runFrameLoop(src, opened.rig, arm.get(), motion.has_value(), {maxFrames, true}, hooks);
    if (loop.end == hw::FrameLoopEnd::Stopped)
        std::cerr << "record: interrupted" << (arm ? " (arm stopped)" : "") << "; the " << writer.framesWritten()
                  << " frames written are kept\n";
    progressDone();
    if (arm && arm->busy()) arm->stop();
    if (writer.framesWritten() == 0) throw Error("--source " + spec + " delivered no frames; " + out + " holds none");
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("recorded %lld frames of %s at %.2f Hz to %s in %.1f s\n", static_cast<long long>(writer.framesWritten()),
                src.description().c_str(), src.frameRate_hz(), out.c_str(), s);
    return 0;
}

int runTrackEval(int argc, char** argv) {
    Args args = argsFor("track-eval", argc, argv);
    hw::Settings settings;
    applySettings(settings, args, {{"speed", "tracker.arm_speed_mps"}});
    std::string spec = args.require("source"), jsonPath = args.require("json");
    int maxFrames = args.getInt("frames", 0);
    // ArmSpeed of eq. 1: here the fastest a scene point moves relative to the camera (--speed is
    // tracker.arm_speed_mps; without either, 1 m/s).
    constexpr double kSceneSpeed_mps = 1.0;
    if (args.has("speed") && !(settings.tracker.arm_speed_mps > 0))
        throw Error("--speed (tracker.arm_speed_mps) must be positive for track-eval, got " + args.get("speed", ""));
    const double speed = settings.tracker.arm_speed_mps > 0 ? settings.tracker.arm_speed_mps : kSceneSpeed_mps;
    hw::OpenedSource opened = hw::openSource(spec, settings, sourceOptions(args));
    hw::StereoSource& src = *opened.source;
    StereoFeatureExtractor extractor(settings.sift, settings.stereo, src.calibration());
    TrajectoryTracker tracker(settings.tracker, speed);
    std::map<int64_t, int64_t> framesOf;  // trajectory id -> frames it was seen in
    int64_t frames = 0;
    double features = 0, ms = 0;
    nlohmann::json perFrame = nlohmann::json::array();
    installInterruptHandler();
    while ((maxFrames == 0 || frames < maxFrames) && !interrupted()) {
        auto frame = src.next();
        if (!frame) break;
        auto t0 = std::chrono::steady_clock::now();
        StereoFeatureSet set = extractor.process(frame->left, frame->right);
        TrackerUpdate u = tracker.update(set, frame->index, frame->time_s);
        ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        tracker.forEach([&](const Trajectory& t) {
            if (t.headFrame == frame->index) ++framesOf[t.id];
        });
        features += double(set.features.size());
        perFrame.push_back({{"index", frame->index}, {"time_s", frame->time_s}, {"stereo_features", set.features.size()},
                            {"joined", u.joined}, {"started", u.started}, {"live", tracker.size()}});
        ++frames;
        progress("track-eval: frame " + std::to_string(frames) + ", " + std::to_string(set.features.size()) +
                 " stereo features, " + std::to_string(tracker.size()) + " trajectories");
    }
    progressDone();
    if (frames == 0) throw Error("--source " + spec + " delivered no frames");
    std::vector<int64_t> lengths;
    for (const auto& [id, n] : framesOf)
        if (n >= 2) lengths.push_back(n);
    std::sort(lengths.begin(), lengths.end());
    double median = 0;
    if (!lengths.empty())
        median = lengths.size() % 2 ? double(lengths[lengths.size() / 2])
                                    : 0.5 * double(lengths[lengths.size() / 2 - 1] + lengths[lengths.size() / 2]);
    int64_t longest = lengths.empty() ? 0 : lengths.back();
    size_t atLeast10 = size_t(std::count_if(lengths.begin(), lengths.end(), [](int64_t n) { return n >= 10; }));
    nlohmann::json doc = {{"source", src.description()},
                          {"frames", frames},
                          {"features_per_frame", features / double(frames)},
                          {"trajectories", lengths.size()},
                          {"trajectories_started", framesOf.size()},
                          {"median_trajectory_length", median},
                          {"longest_trajectory", longest},
                          {"trajectories_10_frames_or_more", atLeast10},
                          {"arm_speed_mps", speed},
                          {"ms_per_frame", ms / double(frames)},
                          {"per_frame", perFrame}};
    writeJson(doc, jsonPath);
    std::printf("track-eval: %lld frames of %s, %.0f stereo features per frame, %zu trajectories seen at least twice, "
                "median length %.1f frames, longest %lld, %zu of 10 frames or more (%.0f ms per frame)\n",
                static_cast<long long>(frames), src.description().c_str(), features / double(frames), lengths.size(),
                median, static_cast<long long>(longest), atLeast10, ms / double(frames));
    return 0;
}

}  // namespace heft::app
