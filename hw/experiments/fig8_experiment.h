#pragma once
// Paper 1, Figure 8 on the simulated rig. The autonomous database grows snapshot by snapshot (up
// to 18 per object); the manual baseline is six snapshots per object segmented "by hand", which in
// the simulator is the ground-truth mask of the held object; both are scored on nine cluttered
// test scenes per object (the object held among other objects that partly occlude it, the arm in
// view) with the same recognizer. `heft experiment fig8` and the window run this one function.
#include "core/recog/test_set.h"
#include "hw/experiments/experiment_hooks.h"
#include "hw/settings.h"

#include <nlohmann/json_fwd.hpp>

#include <map>
#include <string>
#include <vector>

namespace heft::hw::experiments {

inline constexpr int kFig8ManualSnapshots = 6;

struct Fig8Options {
    int objects = 10;
    int snapshots = 18;        // per object (hw::sim::kSnapshotsPerPath)
    int scenes = 9;            // test scenes per object
    bool nativeRate = false;
    double occlusion = 0.3;    // fraction of the target hidden, 0 to 0.99
    std::string outDir;        // "": no databases; else auto/manual/testset.heftdb, fresh
    void validate() const;     // heft::Error naming the option; also that outDir holds none of the three
};

// One database recognised on the test scenes.
struct Fig8Score {
    int snapshots = 0;  // per object
    size_t databaseFeatures = 0;
    TestSetScore score;
};

struct Fig8Result {
    Fig8Options options;
    size_t testImages = 0;
    int seed = 0;
    std::string textures, stereoMode;
    std::vector<Fig8Score> autonomous;  // with its first 1, 2, ... snapshots per object
    Fig8Score manual;
    std::map<std::string, std::string> databases;  // auto, manual, testset -> path (with outDir)
    const TestSetScore& autoFinal() const;  // the autonomous database with every snapshot
};

Fig8Result runFig8(const Fig8Options& options, const Settings& settings, const ExperimentHooks& hooks = {});

nlohmann::json toJson(const Fig8Result& result);  // `heft experiment fig8`'s JSON

}  // namespace heft::hw::experiments
