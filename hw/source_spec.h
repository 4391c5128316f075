#pragma once
// One way to name a source on the command line and in the window:
//   sim                 the simulated rig (its arm starts the default motion)
//   recording:DIR       a Heft recording (hw/recording.h)
//   euroc:DIR           an EuRoC/ASL stereo sequence (mav0/cam0|cam1), rectified on load
//   middlebury:DIR      a Middlebury 2014 pair (im0.png, im1.png, calib.txt)
//   folder:DIR          left/ and right/ images (or left*/right* files) with a calibration
//   uvc:DEV[,DEV]       live UVC cameras (V4L2): two devices, or one side-by-side device
//   stream:URL          a network stereo camera, side by side (what OpenCV's FFmpeg back end opens)
#include "hw/settings.h"
#include "hw/stereo_source.h"

#include <memory>
#include <string>

namespace heft::hw {

namespace sim { class SimRig; }

struct SourceOptions {
    std::string calib;          // folder: and uvc: sources (folder: defaults to DIR/calib.yml)
    double frameRate_hz = 15;   // folder: sources, which have no timestamps
    int width = 0, height = 0;  // uvc: requested resolution (0: the device's default)
    double cameraFps = 0;       // uvc: requested frame rate (0: the device's default); stream: its nominal rate (0: measured)
};

struct OpenedSource {
    std::unique_ptr<StereoSource> source;
    sim::SimRig* rig = nullptr;  // the same object, when it is the simulated rig
};

// Throws heft::Error naming the spec, and listing the forms above, when it cannot be opened.
OpenedSource openSource(const std::string& spec, const Settings& settings, const SourceOptions& options = {});

// The forms above, one per line, for error messages and --help.
std::string sourceForms();

}  // namespace heft::hw
