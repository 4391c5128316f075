#include "hw/source_spec.h"

#include "core/error.h"
#include "hw/recording.h"
#include "hw/sim/sim_rig.h"
#include "hw/sources/image_list_source.h"
#include "hw/sources/uvc_stereo_source.h"

namespace heft::hw {

namespace {
constexpr double kStreamOpenTimeout_s = 5.0;  // s: a network camera that has not answered by then is not there
constexpr double kStreamReadTimeout_s = 1.0;  // s: a stream silent this long has stalled
}  // namespace

std::string sourceForms() {
    return "  sim                the simulated rig\n"
           "  recording:DIR      a Heft recording\n"
           "  euroc:DIR          an EuRoC/ASL stereo sequence (mav0/cam0|cam1)\n"
           "  middlebury:DIR     a Middlebury pair (im0.png, im1.png, calib.txt)\n"
           "  folder:DIR         left/ and right/ images with calib.yml (or --calib FILE)\n"
           "  uvc:DEV[,DEV]      live UVC cameras: two devices, or one side-by-side (needs --calib FILE)\n"
           "  stream:URL         a network stereo camera, side by side (MJPEG over HTTP, RTSP: what FFmpeg opens; needs --calib FILE)\n";
}

OpenedSource openSource(const std::string& spec, const Settings& settings, const SourceOptions& options) {
    OpenedSource out;
    if (spec == "sim") {
        auto rig = sim::makeSimRig(settings.sim);
        rig->arm().execute(rig->defaultMotion());
        out.rig = rig.get();
        out.source = std::move(rig);
        return out;
    }
    auto colon = spec.find(':');
    std::string kind = spec.substr(0, colon), arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
    if (colon == std::string::npos || arg.empty())
        throw Error("--source " + spec + ": unknown source; the forms are\n" + sourceForms());
    if (kind == "recording") {
        out.source = std::make_unique<RecordingSource>(arg);
    } else if (kind == "euroc") {
        out.source = openEuroc(arg);
    } else if (kind == "middlebury") {
        out.source = openMiddlebury(arg);
    } else if (kind == "folder") {
        out.source = openImageFolder(arg, options.calib, options.frameRate_hz);
    } else if (kind == "uvc") {
        if (options.calib.empty())
            throw Error("--source " + spec + ": a live camera needs its calibration (--calib FILE; `heft calibrate` makes one)");
        std::vector<std::unique_ptr<CameraDevice>> devices;
        size_t start = 0;
        while (start <= arg.size()) {
            size_t comma = arg.find(',', start);
            std::string dev = arg.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            if (!dev.empty()) devices.push_back(makeV4l2Camera(dev));
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        UvcParams p;
        p.width = options.width, p.height = options.height, p.fps = options.cameraFps;
        out.source = std::make_unique<UvcStereoSource>(std::move(devices), StereoCalibration::load(options.calib), p);
    } else if (kind == "stream") {
        if (options.calib.empty())
            throw Error("--source " + spec + ": a network camera needs its calibration (--calib FILE; `heft calibrate` makes one)");
        std::vector<std::unique_ptr<CameraDevice>> devices;
        devices.push_back(makeNetworkCamera(arg, kStreamOpenTimeout_s, kStreamReadTimeout_s, options.cameraFps));
        UvcParams p;
        p.kind = "stream";
        p.reconnect_attempts = 1;  // a stream that stalled for the read timeout gets one reopen
        out.source = std::make_unique<UvcStereoSource>(std::move(devices), StereoCalibration::load(options.calib), p);
    } else {
        throw Error("--source " + spec + ": unknown source kind '" + kind + "'; the forms are\n" + sourceForms());
    }
    return out;
}

}  // namespace heft::hw
