#include "core/rgbd/extract_params.h"

#include "core/error.h"

namespace heft {

void ExtractParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_EXTRACT_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void ExtractParams::validate() const {
    const std::string prefix = "extract.";
    HEFT_EXTRACT_PARAMS(HEFT_PARAM_CHECK)
    if (max_cluster_points < min_cluster_points)
        throw Error("extract.max_cluster_points must be at least extract.min_cluster_points");
}

}  // namespace heft
