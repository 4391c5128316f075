// Three points fix a rigid transform: a stereo detection needs recog.min_inliers of them.
#include "core/recog/acceptance/acceptance_test.h"

namespace heft {

AcceptanceTest enoughRigidInliers() {
    return {"enough_rigid_inliers", {"recog.min_inliers"}, [](Detection& d, const AcceptanceInput& in) {
                if (d.inliers >= in.params.min_inliers) return std::string();
                return "too few inliers of a rigid transform (" + std::to_string(d.inliers) + " < " +
                       std::to_string(in.params.min_inliers) + ")";
            }};
}

}  // namespace heft
