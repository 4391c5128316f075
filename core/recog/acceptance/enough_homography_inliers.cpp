// Four matches fit any homography: a detection needs recog.min_homography_inliers of them.
#include "core/recog/acceptance/acceptance_test.h"

namespace heft {

AcceptanceTest enoughHomographyInliers() {
    return {"enough_homography_inliers", {"recog.min_homography_inliers"}, [](Detection& d, const AcceptanceInput& in) {
                if (d.inliers >= in.params.min_homography_inliers) return std::string();
                return "too few inliers (" + std::to_string(d.inliers) + " < " + std::to_string(in.params.min_homography_inliers) + ")";
            }};
}

}  // namespace heft
