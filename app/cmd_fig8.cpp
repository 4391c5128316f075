// heft experiment fig8: paper 1, Figure 8 on the simulated rig (hw/experiments/fig8_experiment.h),
// its curve printed as it is found and its result written as JSON.
#include "app/experiment_fig8.h"

#include "app/common.h"
#include "app/experiment_cli.h"
#include "app/json_file.h"
#include "hw/experiments/fig8_experiment.h"
#include "hw/sim/sim_session.h"

#include <cstdio>

namespace heft::app {

int runFig8(const Args& args, hw::Settings& settings) {
    hw::experiments::Fig8Options o;
    o.objects = args.getInt("objects", 10);
    o.snapshots = args.getInt("snapshots", hw::sim::kSnapshotsPerPath);
    o.scenes = args.getInt("scenes", o.scenes);
    o.nativeRate = args.has("native-rate");
    // The fraction of the target hidden: 0 to 0.99 (all of it hidden leaves nothing to find).
    o.occlusion = args.getDouble("occlusion", 0.3, 0, 0.99, "of the target");
    o.outDir = args.get("out", "");
    o.validate();
    const std::string jsonPath = args.require("json");
    hw::experiments::Fig8Result r = hw::experiments::runFig8(o, settings, cliExperimentHooks());
    writeJson(hw::experiments::toJson(r), jsonPath);
    std::printf("fig8: %d objects, %zu test images -> %s\n", o.objects, r.testImages, jsonPath.c_str());
    return 0;
}

}  // namespace heft::app
