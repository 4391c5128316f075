#pragma once
// Paper 2's Figure 4.1 study: artificial objects that differ only in shape (one green material on
// white), their Gray-SIFT signatures compared by histogram intersection in the local and the
// radial orientation scheme: radial tells the shapes apart, local barely. `heft experiment
// radial-shapes` runs it.
#include "hw/experiments/experiment_hooks.h"
#include "hw/settings.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace heft::hw::experiments {

struct ShapeIntersections {
    std::string orientation;                 // local or radial
    std::vector<std::vector<double>> matrix;  // [shape][shape], histogram intersection
    double offDiagonalMin = 1, offDiagonalMax = 0;
    std::vector<size_t> keypoints;            // per shape
};

struct RadialShapesResult {
    std::vector<std::string> shapes;
    std::vector<ShapeIntersections> orientations;  // local, radial
};

RadialShapesResult runRadialShapes(const Settings& settings, const ExperimentHooks& hooks = {});
nlohmann::json toJson(const RadialShapesResult& result);  // `heft experiment radial-shapes`'s JSON

}  // namespace heft::hw::experiments
