#pragma once
// heft experiment rgbd (paper 2's benchmark: objects learned from one view, recognised in
// cluttered scenes) and heft experiment radial-shapes (its Figure 4.1 study), and the pieces
// rgbd-teach / rgbd-recognize share with them.
#include "app/cli_args.h"
#include "core/rgbd/rgbd_pipeline.h"
#include "hw/rgbd/rgbd_sim.h"
#include "hw/experiments/rgbd_experiment.h"
#include "hw/settings.h"

namespace heft::app {

int runRgbdExperiment(const Args& args, hw::Settings& settings);
int runRadialShapes(const Args& args, hw::Settings& settings);

// One simulated capture as the pipeline sees it (ground truth stays in the capture).
RgbdFrame rgbdFrameOf(const hw::sim::RgbdCapture& capture);
using hw::experiments::truthOfSegment;

}  // namespace heft::app
