// heft experiment rgbd and radial-shapes (hw/experiments/rgbd_experiment.h,
// radial_shapes_experiment.h), run with the command line's hooks, their results written as JSON.
#include "app/experiment_rgbd.h"

#include "app/experiment_cli.h"
#include "app/json_file.h"
#include "hw/experiments/radial_shapes_experiment.h"
#include "hw/experiments/rgbd_experiment.h"

#include <cstdio>

namespace heft::app {

RgbdFrame rgbdFrameOf(const hw::sim::RgbdCapture& c) { return c.frame(); }

int runRgbdExperiment(const Args& args, hw::Settings& settings) {
    hw::experiments::RgbdOptions o;
    o.objects = args.getInt("objects", o.objects), o.scenes = args.getInt("scenes", o.scenes);
    o.validate();
    const std::string jsonPath = args.require("json");
    hw::experiments::RgbdResult r = hw::experiments::runRgbdExperiment(o, settings, cliExperimentHooks());
    writeJson(hw::experiments::toJson(r), jsonPath);
    std::printf("experiment rgbd: %d objects, one training view each, %d scenes (%d objects in them, %d segmented); "
                "paper: Fused + Radial 0.79\n",
                o.objects, o.scenes, r.objectsInScenes, r.objectsSegmented);
    return 0;
}

int runRadialShapes(const Args& args, hw::Settings& settings) {
    const std::string jsonPath = args.require("json");
    writeJson(hw::experiments::toJson(hw::experiments::runRadialShapes(settings, cliExperimentHooks())), jsonPath);
    return 0;
}

}  // namespace heft::app
