// A contrario (verification.h): how many detections this good chance alone would give, with
// matches landing anywhere in the outline; accepted at recog.max_log_nfa.
#include "core/recog/acceptance/acceptance_test.h"
#include "core/recog/verification.h"

namespace heft {

AcceptanceTest homographyNotChance() {
    return {"homography_not_chance", {"recog.ransac_px", "recog.max_log_nfa"}, [](Detection& d, const AcceptanceInput& in) {
                const double radius = in.params.ransac_px * in.scene.pixelScale;  // in the scene's working pixels
                const double area = outlineArea(clipToImage(d.corners, in.scene.imageSize));
                d.logNfa = logNfaHomography(d.viewMatches, d.inliers, radius, area, in.tests);
                return chanceReason(d, in.params.max_log_nfa);
            }};
}

}  // namespace heft
