#pragma once
// Paper 2's benchmark on the simulated RGB-D rig: every object learned from one view (its
// largest segment, self-supervised), then recognised in cluttered table-top scenes, with each
// feature (Gray-SIFT, CyColor, fused) in each orientation scheme (radial, local). `heft experiment
// rgbd` runs it; rgbd-teach / rgbd-recognize share its scoring of a segment against the truth.
#include "core/rgbd/rgbd_pipeline.h"
#include "hw/experiments/experiment_hooks.h"
#include "hw/rgbd/rgbd_sim.h"
#include "hw/settings.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace heft::hw::experiments {

struct RgbdOptions {
    int objects = 18;
    int scenes = 42;
    void validate() const;  // heft::Error naming the option
};

struct RgbdRow {
    std::string orientation, feature;
    double recognitionRate = 0;
    int correct = 0, objects = 0;  // of the objects present in the scenes
    double training_s = 0;
    std::vector<std::vector<int>> confusion;  // [truth][given]; the last column: present, not segmented
};

struct RgbdResult {
    RgbdOptions options;
    unsigned seed = 0;
    int objectsInScenes = 0, objectsSegmented = 0, trainingViewsWithoutObject = 0;
    std::vector<RgbdRow> rows;  // radial, then local; gray, cycolor, fused each
    double prepare_s = 0;
    double segmentationRate() const { return objectsInScenes ? double(objectsSegmented) / objectsInScenes : 0; }
};

RgbdResult runRgbdExperiment(const RgbdOptions& options, const Settings& settings, const ExperimentHooks& hooks = {});
nlohmann::json toJson(const RgbdResult& result);  // `heft experiment rgbd`'s JSON

// The ground-truth object (index) a segment covers: the majority of its cluster's points, when at
// least half of them belong to one object; -1 otherwise. Evaluation only.
int truthOfSegment(const sim::RgbdCapture& capture, const Extraction& extraction, int cluster);

}  // namespace heft::hw::experiments
