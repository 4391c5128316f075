#pragma once
// Parameters of table-top object extraction (paper 2, section III-A), apart so that the settings
// registry does not pull in PCL.
#include "core/params.h"

#include <string>

namespace heft {

#define HEFT_EXTRACT_PARAMS(X)                                                                                 \
    X(std::string, method, "euclidean", oneOf("euclidean|lccp"), "", "Clustering after the plane is removed: euclidean (the paper) or lccp") \
    X(double, max_depth_m, 1.5, inRange(0, 100), "m", "Points farther than this along z are dropped first: the table is near (0: keep all) [bound: beyond any depth sensor]") \
    X(double, voxel_m, 0.005, inRange(0.001, 1), "m", "Voxel grid leaf size (paper: 5 mm) [bound: finer than a depth sensor resolves, and PCL's voxel indices overflow]")                                      \
    X(double, plane_distance_m, 0.005, aboveUpTo(0, 1), "m", "RANSAC plane: inlier distance (paper: 5 mm) [bound: larger than a table top]")                    \
    X(int, plane_iterations, 1000, inRange(1, 1000000), "count", "RANSAC plane: iterations [bound: a million take seconds]")                                       \
    X(double, cluster_tolerance_m, 0.04, aboveUpTo(0, 1), "m", "Euclidean clustering: neighbour distance (paper: 4 cm) [bound: larger than a table top]")        \
    X(int, min_cluster_points, 50, inRange(1, 100000000), "points", "Clusters of fewer voxels are dropped [bound: more points than a depth image holds]")                          \
    X(int, max_cluster_points, 200000, inRange(1, 100000000), "points", "Clusters of more voxels are dropped [bound: more points than a depth image holds]")                       \
    X(bool, on_table, true, noLimit(), "", "Keep only clusters standing on the plane: above it and inside its outline") \
    X(double, supervoxel_m, 0.008, inRange(0.001, 1), "m", "LCCP: supervoxel voxel resolution [bound: finer than a depth sensor resolves, and the octree grows without end]")                                  \
    X(double, seed_m, 0.03, inRange(0.001, 1), "m", "LCCP: supervoxel seed resolution [bound: as extract.supervoxel_m]")                                          \
    X(double, concavity_deg, 10.0, inRange(0, 180), "deg", "LCCP: concavity tolerance between patches")

struct ExtractParams {
    HEFT_EXTRACT_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "extract.");
    void validate() const;
};

}  // namespace heft
