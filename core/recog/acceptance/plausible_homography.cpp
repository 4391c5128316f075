// The homography maps the learned image to something a flat object seen by a camera can look
// like (verification.h implausibleHomography).
#include "core/recog/acceptance/acceptance_test.h"
#include "core/recog/verification.h"

namespace heft {

AcceptanceTest plausibleHomography() {
    return {"plausible_homography",
            {"recog.max_anisotropy", "recog.max_perspective", "recog.max_scale", "recog.min_outline_px", "recog.min_inside"},
            [](Detection& d, const AcceptanceInput& in) {
                const RecognitionParams& p = in.params;
                const HomographyLimits limits{p.max_anisotropy, p.max_perspective, p.max_scale, p.min_outline_px, p.min_inside};
                return implausibleHomography(d.homography, in.model, in.scene.imageSize, in.scene.pixelScale, limits);
            }};
}

}  // namespace heft
