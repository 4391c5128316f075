#include "core/rgbd/extract_params.h"

#include "core/error.h"

namespace heft {

void ExtractParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_EXTRACT_PARAMS(HEFT_PARAM_BIND)
}

void ExtractParams::validate() const {
    if (method != "euclidean" && method != "lccp") throw Error("extract.method must be euclidean or lccp, not '" + method + "'");
    if (!(voxel_m > 0 && plane_distance_m > 0 && cluster_tolerance_m > 0 && supervoxel_m > 0 && seed_m > 0))
        throw Error("extract.*_m lengths must be positive");
    if (plane_iterations < 1 || min_cluster_points < 1 || max_cluster_points < min_cluster_points)
        throw Error("extract.plane_iterations and the cluster size limits must be positive, min <= max");
}

}  // namespace heft
