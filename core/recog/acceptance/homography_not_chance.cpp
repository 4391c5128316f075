// A contrario (verification.h): how many detections this good chance alone would give, with
// matches landing anywhere in the outline; accepted at recog.max_log_nfa.
#include "core/recog/acceptance/acceptance_test.h"
#include "core/recog/verification.h"

#include <cstdio>

namespace heft {

AcceptanceTest homographyNotChance() {
    return {"homography_not_chance", {"recog.ransac_px", "recog.max_log_nfa"}, [](Detection& d, const AcceptanceInput& in) {
                const double radius = in.params.ransac_px * in.scene.pixelScale;  // in the scene's working pixels
                const double area = outlineArea(clipToImage(d.corners, in.scene.imageSize));
                d.logNfa = logNfaHomography(d.viewMatches, d.inliers, radius, area, in.tests);
                if (!(d.logNfa > in.params.max_log_nfa)) return std::string();
                char text[160];
                std::snprintf(text, sizeof text, "the inliers could be chance: %d of %d matches, log10 NFA %.1f > %.1f",
                              d.inliers, d.viewMatches, d.logNfa, in.params.max_log_nfa);
                return std::string(text);
            }};
}

}  // namespace heft
