#pragma once
// Parameters of table-top object extraction (paper 2, section III-A), apart so that the settings
// registry does not pull in PCL.
#include "core/params.h"

#include <string>

namespace heft {

#define HEFT_EXTRACT_PARAMS(X)                                                                                 \
    X(std::string, method, "euclidean", oneOf("euclidean|lccp"), "", "Clustering after the plane is removed: euclidean (the paper) or lccp") \
    X(double, max_depth_m, 1.5, atLeast(0), "m", "Points farther than this along z are dropped first: the table is near (0: keep all)") \
    X(double, voxel_m, 0.005, above(0), "m", "Voxel grid leaf size (paper: 5 mm)")                                      \
    X(double, plane_distance_m, 0.005, above(0), "m", "RANSAC plane: inlier distance (paper: 5 mm)")                    \
    X(int, plane_iterations, 1000, atLeast(1), "count", "RANSAC plane: iterations")                                       \
    X(double, cluster_tolerance_m, 0.04, above(0), "m", "Euclidean clustering: neighbour distance (paper: 4 cm)")        \
    X(int, min_cluster_points, 50, atLeast(1), "points", "Clusters of fewer voxels are dropped")                          \
    X(int, max_cluster_points, 200000, atLeast(1), "points", "Clusters of more voxels are dropped")                       \
    X(bool, on_table, true, noLimit(), "", "Keep only clusters standing on the plane: above it and inside its outline") \
    X(double, supervoxel_m, 0.008, above(0), "m", "LCCP: supervoxel voxel resolution")                                  \
    X(double, seed_m, 0.03, above(0), "m", "LCCP: supervoxel seed resolution")                                          \
    X(double, concavity_deg, 10.0, inRange(0, 180), "deg", "LCCP: concavity tolerance between patches")

struct ExtractParams {
    HEFT_EXTRACT_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "extract.");
    void validate() const;
};

}  // namespace heft
