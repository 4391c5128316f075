#pragma once
// How much of each object Heft recognises from every side (issue 22). Every object (cubes: six
// faces, each its own image) is taught with each motion (the paper's square, the all-aspect
// motion), each with an arm database trained on the same motion; then each is recognised in
// cluttered views with the wrist turned to every yaw and tilted to every pitch, scored by the
// simulator's labels (the detected fraction of the object's features, false matches) and the
// pose against the simulator's truth. `heft experiment aspects` and the window run this function;
// the window's plot reads the typed result (aspectsFromJson for a saved one).
#include "hw/experiments/experiment_hooks.h"
#include "hw/settings.h"
#include "hw/sim/sim_params.h"

#include <nlohmann/json_fwd.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace heft::hw::experiments {

struct AspectsOptions {
    int objects = 3;
    double yawStep_deg = 30;
    std::vector<double> pitches_deg{-60, -30, 0, 30, 60};
    std::vector<std::string> motions{"square", "all-aspect"};  // square, turn, all-aspect
    // The grasps of the motions that turn the object (the square: one, the rig's own).
    std::vector<sim::GraspAngles> grasps{std::begin(sim::kAllSidesGrasps), std::end(sim::kAllSidesGrasps)};
    std::string views = "free";  // free: the object alone in clutter; held: in the gripper, the wrist turned
    std::string outDir;          // "": no databases; else the test set and each motion's database, fresh
    void validate() const;       // heft::Error naming the option
    std::vector<double> yaws_deg() const;  // 0, yawStep, ... below 360
    std::vector<sim::GraspAngles> graspsOf(const std::string& motion) const;
};

// One test view recognised with one motion's database.
struct AspectsView {
    std::string motion, object;
    double yaw_deg = 0, pitch_deg = 0;
    std::optional<double> detected;  // the object's features recognised; none when the view shows none
    double falseFraction = 0;        // background features recognised as an object
    int objectFeatures = 0, falseMatches = 0;
    std::optional<double> poseError_mm, poseError_deg;
    std::optional<int> inliers;      // of the detection that gave the pose
    int falseInliers = 0, falseBesideDetection = 0, falseWithoutDetection = 0;  // where the false matches come from
};

// One object over every view of one motion.
struct AspectsObjectSummary {
    std::string motion, object;
    std::optional<double> minDetectedOverYaw;  // the least over yaws of the fraction over every pitch
    size_t snapshots = 0, grasps = 0;
    std::optional<double> minDetectedAtPitch0, minDetectedAtPitch0Confirmable;
    int levelViewsTooFewFeatures = 0;
    std::optional<double> medianPoseError_mm, medianPoseError_deg;
    size_t posedViews = 0;
};

struct AspectsMotion {
    std::string motion;
    std::vector<AspectsView> views;
    std::vector<AspectsObjectSummary> objects;
    double detected = 0, falseRate = 0, maxFalsePerView = 0;  // every view together
};

struct AspectsResult {
    AspectsOptions options;
    int seed = 0;
    std::string stereoMode, textures;
    bool nativeRate = true;
    int turnIntervalFrames = 0;
    std::vector<AspectsMotion> motions;
    std::string testset;                           // with outDir
    std::map<std::string, std::string> databases;  // motion -> path, with outDir
};

// settings.sim.motion is set to each motion in turn while it is taught, and given back after.
AspectsResult runAspects(const AspectsOptions& options, Settings& settings, const ExperimentHooks& hooks = {});

nlohmann::json toJson(const AspectsResult& result);  // `heft experiment aspects`'s JSON
// A saved result read back (the window's plot of an earlier run); heft::Error naming `what` and
// the key when it is not an aspects result.
AspectsResult aspectsFromJson(const nlohmann::json& doc, const std::string& what);

}  // namespace heft::hw::experiments
