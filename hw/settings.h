#pragma once
// Every tunable of Heft in one place: each stage's Params, bound into one registry under
// "<group>.<name>", for --set, `heft params` and the GUI's settings panel.
#include "core/params.h"
#include "core/recog/learn_params.h"
#include "core/recog/recognition_params.h"
#include "core/rgbd/extract_params.h"
#include "core/rgbd/rgbd_features.h"
#include "core/sift_features.h"
#include "core/stereo_matcher.h"
#include "core/teach/arm_database.h"
#include "core/teach/motion_filter.h"
#include "core/teach/refiner.h"
#include "core/teach/snapshotter.h"
#include "core/teach/teaching_engine.h"
#include "core/teach/trajectory_tracker.h"
#include "hw/arm_drivers/driver_params.h"
#include "hw/rgbd/rgbd_sim.h"
#include "hw/sim/sim_params.h"

namespace heft::hw {

struct Settings {
    SiftParams sift;
    StereoParams stereo;
    TrackerParams tracker;
    SnapshotParams snapshot;
    ArmParams arm;
    MotionParams motion;
    RegionParams region;
    RefineParams refine;
    RecognitionParams recog;
    LearnParams learn;
    ExtractParams extract;
    RgbdFeatureParams rgbd;
    sim::SimParams sim;
    DriverParams driver;
    sim::RgbdSimParams rgbdSim;

    TeachParams teach() const { return {sift, stereo, tracker, snapshot, motion, region}; }

    Settings() { bindAll(); }
    Settings(const Settings&) = delete;  // the registry holds pointers into this object
    Settings& operator=(const Settings&) = delete;
    ParamSet& registry() { return registry_; }
    const ParamSet& registry() const { return registry_; }
    // Every value against its limits and every group's rules (throws heft::Error naming one).
    void validate() const { registry_.validateAll(); }
    // Every value as a JSON object (what a session stores as its parameters).
    std::string json() const { return registry_.valuesJson(); }
private:
    void bindAll();
    ParamSet registry_;
};

}  // namespace heft::hw
