// heft experiment live (hw/experiments/live_experiment.h): its options read from the command line,
// run with the command line's hooks, its result written as JSON.
#include "app/experiment_live.h"

#include "app/experiment_cli.h"
#include "app/json_file.h"
#include "core/io/atomic_file.h"
#include "hw/experiments/live_experiment.h"

#include <filesystem>
#include <sstream>

namespace heft::app {

int runLiveExperiment(const Args& args, hw::Settings& settings) {
    const std::string jsonPath = args.require("json");
    checkWritable(jsonPath);
    hw::experiments::LiveOptions o;
    o.heft = std::filesystem::read_symlink("/proc/self/exe").string();  // this heft serves the rigs
    o.servedAssignments = args.assignments();
    o.motions.clear();
    std::stringstream ss(args.get("motions", "square,all-aspect"));
    for (std::string m; std::getline(ss, m, ',');)
        if (!m.empty()) o.motions.push_back(m);
    o.poses = args.has("poses") ? args.getInt("poses", 0, 3, 200) : 0;
    o.placements = args.getInt("placements", 20, 0, 1000);
    o.database = args.get("database", ""), o.handEye = args.get("hand-eye", "");
    if (args.has("database")) o.maxYaw_deg = args.getDouble("max-yaw", 180, 0, 180, "deg");
    if (args.has("out")) o.outDir = args.require("out");
    o.validate(settings);
    writeJson(hw::experiments::toJson(hw::experiments::runLiveExperiment(o, settings, cliExperimentHooks())), jsonPath);
    return 0;
}

}  // namespace heft::app
