// heft recognize --source CAMERA: a live stream recognised frame after frame; with --hand-eye
// each detection's pose also in the arm's base frame; with --serve PORT each frame's detections
// go to TCP clients as JSON lines (docs/detection-stream.md).
#include "app/cli_session.h"
#include "app/common.h"
#include "app/json_file.h"
#include "app/recognition_output.h"
#include "app/recognize_stream.h"
#include "core/calib/hand_eye_file.h"
#include "core/error.h"
#include "core/recog/index_file.h"
#include "core/recog/recognizer.h"
#include "core/recog/stereo_scene.h"
#include "core/sift_features.h"
#include "core/stereo_matcher.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/net/line_broadcaster.h"
#include "hw/source_spec.h"
#include "hw/sources/continuous_source.h"

#include "core/io/transform_json.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace heft::app {

namespace {

constexpr const char* kStreamProtocol = "heft-detections/1";

nlohmann::json vectorJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json detectionLine(double time_s, int64_t frame, const Recognition& r, const std::optional<Eigen::Isometry3d>& baseFromCamera,
                             const std::function<bool(const Detection&)>& inObjectFrame) {
    nlohmann::json detections = nlohmann::json::array();
    for (const Detection& d : r.detections) {
        nlohmann::json j = {{"object", d.object}, {"inliers", d.inliers}};
        if (std::isfinite(d.logNfa)) j["log10_nfa"] = d.logNfa;
        if (d.pose && d.position_m) {
            j["position_camera_m"] = vectorJson(*d.position_m);
            j["pose_camera"] = transformJson(*d.pose);
            if (baseFromCamera) {
                j["position_base_m"] = vectorJson(*baseFromCamera * *d.position_m);
                j["pose_base"] = transformJson(*baseFromCamera * *d.pose);
            }
            // Learned with the arm's poses: the pose is the object's own frame (the gripper's as it
            // held the object), its origin where the gripper held it.
            if (inObjectFrame && inObjectFrame(d)) {
                j["object_pose_camera"] = transformJson(*d.pose);
                if (baseFromCamera) j["object_pose_base"] = transformJson(*baseFromCamera * *d.pose);
            }
        }
        detections.push_back(std::move(j));
    }
    return {{"time_s", time_s}, {"frame", frame}, {"detections", detections}};
}

int recognizeStream(const Args& args, hw::Settings& settings, const db::ObjectDatabase& database) {
    hw::SourceOptions o;
    o.calib = args.get("calib", "");
    o.cameraFps = args.getDouble("camera-fps", 0, 0, 1000, "Hz");
    const std::string spec = args.require("source");
    hw::OpenedSource opened = hw::openSource(spec, settings, o);
    std::unique_ptr<hw::StereoSource> source = std::move(opened.source);
    const bool live = spec != "sim" && spec.rfind("recording:", 0) != 0;
    const StereoCalibration calib = source->calibration().rectifiedGeometry();
    // A live camera is read without pause: the recognition takes the newest frames, never old ones.
    if (live) source = std::make_unique<hw::ContinuousSource>(std::move(source), 1);
    std::optional<Eigen::Isometry3d> baseFromCamera;
    if (args.has("hand-eye")) {
        HandEyeFile f = loadHandEye(args.require("hand-eye"));
        if (std::string why = handEyeCameraMismatch(f, calib); !why.empty()) throw Error(why);
        baseFromCamera = f.baseFromCamera;
    }
    const int maxFrames = args.getInt("frames", 0);
    const std::unique_ptr<Recognizer> library = openRecognizer(database, settings.recog);  // once for the stream
    const Recognizer& recognizer = *library;
    StereoFeatureExtractor extractor(settings.sift, settings.stereo, calib);
    const bool objectFrame = settings.recog.object_frame;
    auto inObjectFrame = [&](const Detection& d) { return objectFrame && recognizer.features().cameraFromGripperOf.count(d.view) > 0; };
    std::unique_ptr<hw::net::LineBroadcaster> serve;
    if (args.has("serve")) {
        nlohmann::json hello = {{"protocol", kStreamProtocol}, {"database", args.require("db")},
                                {"frames", baseFromCamera ? "camera and base" : "camera"}};
        const size_t buffer = size_t(args.getInt("serve-buffer-kb", 256, 1, 1 << 20)) * 1024;
        serve = std::make_unique<hw::net::LineBroadcaster>(args.get("bind", "127.0.0.1"), args.getInt("serve", 0, 0, 65535),
                                                           hello.dump(), 32, buffer);
        std::printf("detections: tcp:%s:%d\n", args.get("bind", "127.0.0.1").c_str(), serve->port());
        std::fflush(stdout);
    }
    installInterruptHandler();
    int64_t frames = 0, withDetection = 0;
    nlohmann::json last = nlohmann::json::array();  // the most recent frames' lines, for --json
    constexpr size_t kKeptLines = 200;
    const auto t0 = std::chrono::steady_clock::now();
    while ((maxFrames == 0 || frames < maxFrames) && !interrupted()) {
        auto frame = source->next();
        if (!frame) break;
        StereoFeatureSet set = extractor.process(frame->left, frame->right);
        SceneFeatures scene = stereoScene(set, calib.fx(), frame->left.size());
        Recognition r = recognizer.recognize(scene);
        const double time = source->captureClock_s().value_or(frame->time_s);
        nlohmann::json line = detectionLine(time, frame->index, r, baseFromCamera, inObjectFrame);
        if (serve) serve->publish(line.dump());
        ++frames;
        if (!r.detections.empty()) ++withDetection;
        last.push_back(std::move(line));
        if (last.size() > kKeptLines) last.erase(last.begin());
        progress("recognize: frame " + std::to_string(frames) + ", " + std::to_string(r.detections.size()) + " detections");
    }
    progressDone();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json doc = {{"source", source->description()},
                          {"frames", frames},
                          {"frames_with_detection", withDetection},
                          {"seconds", seconds},
                          {"frames_per_second", seconds > 0 ? double(frames) / seconds : 0.0},
                          {"base_frame", bool(baseFromCamera)},
                          {"last_frames", last}};
    if (serve)
        doc["serve"] = {{"port", serve->port()}, {"clients_served", serve->clientsServed()}, {"lines_dropped", serve->linesDropped()}};
    writeJson(doc, args.require("json"));
    std::printf("recognized %lld frames of %s (%lld with a detection) at %.1f frames/s\n", static_cast<long long>(frames),
                source->description().c_str(), static_cast<long long>(withDetection), seconds > 0 ? double(frames) / seconds : 0.0);
    return 0;
}

}  // namespace heft::app
