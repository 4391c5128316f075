// heft experiment aspects (issue 22): how much of each object Heft recognises from every side
// (hw/experiments/aspects_experiment.h), its options read from the command line and its result
// written as JSON.
#include "app/experiment_aspects.h"

#include "app/common.h"
#include "app/experiment_cli.h"
#include "app/grasps.h"
#include "app/json_file.h"
#include "hw/experiments/aspects_experiment.h"

#include <cstdio>
#include <sstream>

namespace heft::app {

namespace {

hw::experiments::AspectsOptions aspectsOptions(const Args& args, const hw::Settings& settings) {
    hw::experiments::AspectsOptions o;
    o.objects = args.getInt("objects", 3);
    o.yawStep_deg = args.getDouble("yaw-step", 30, 1, 360, "deg");
    o.pitches_deg = anglesFrom(args.get("pitches", "-60,-30,0,30,60"), "pitches");
    o.motions.clear();
    std::stringstream in(args.get("motions", "square,all-aspect"));
    for (std::string m; std::getline(in, m, ',');) o.motions.push_back(m);
    // The motions that turn the object are taught once per grasp (the object set down and gripped
    // again, turned about the vertical by YAW, first tipped on its side by PITCH: "YAW" or
    // "YAW/PITCH"): the faces the fingers hold in one grasp are seen whole in the next. Four
    // quarter turns and the cube tipped on its side by default (hw::sim::kAllSidesGrasps): whatever
    // the grasp, the wrist yaws that bring a held face to the camera show it in narrow strips beside
    // a finger, and a face turned 30-60 degrees from the camera is learned well only in the grasps
    // that show it at another wrist yaw (level views 0.83 with 0 and 90, 0.94 with all four); the
    // palm hides the top, which the tipped grasp shows as a side face (pitch +60 views 0.10-0.65 in
    // the mean of the cubes without it, 0.80-1.00 with it). The square is the paper's: one grasp.
    hw::sim::SimParams cube = settings.sim;  // the rig's own rule for a grasp, checked before anything is rendered
    cube.object = "cube";
    o.grasps.clear();
    for (const Grasp& g : graspsFrom(args.get("grasps", allSidesGraspList()), cube)) o.grasps.push_back({g.yaw, g.pitch});
    // Test views: the object alone in clutter (free), or held by the gripper, the wrist turned (the
    // fingers then hide the middle of the faces they hold).
    o.views = args.get("views", "free");
    // --out DIR: the labelled views as a test set (`heft compare --testset`, the window's comparison)
    // and each motion's taught objects as a database.
    o.outDir = args.get("out", "");
    o.validate();
    return o;
}

}  // namespace

int runAspects(const Args& args, hw::Settings& settings) {
    const hw::experiments::AspectsOptions o = aspectsOptions(args, settings);
    const std::string jsonPath = args.require("json");
    hw::experiments::AspectsResult r = hw::experiments::runAspects(o, settings, cliExperimentHooks());
    writeJson(hw::experiments::toJson(r), jsonPath);
    std::printf("aspects: %d objects x %zu views, motions %zu -> %s\n", o.objects, o.yaws_deg().size() * o.pitches_deg.size(),
                o.motions.size(), jsonPath.c_str());
    return 0;
}

}  // namespace heft::app
