#include "core/recog/arbitration.h"

#include "core/recog/acceptance/acceptance_test.h"
#include "core/recog/verification.h"

#include <algorithm>
#include <cstdio>

namespace heft {

// Two detections that claim one image region: the one with the stronger evidence keeps it.
void arbitrate(std::vector<Detection>& detections, std::vector<Detection>& rejected, double maxOverlap) {
    std::stable_sort(detections.begin(), detections.end(), [](const Detection& a, const Detection& b) {
        return a.logNfa != b.logNfa ? a.logNfa < b.logNfa : a.inliers > b.inliers;
    });
    std::vector<Detection> kept;
    for (auto& d : detections) {
        const Detection* winner = nullptr;
        double overlap = 0;
        for (const auto& k : kept)
            if ((overlap = outlineOverlap(d.corners, k.corners)) > maxOverlap) {
                winner = &k;
                break;
            }
        if (!winner) {
            kept.push_back(std::move(d));
            continue;
        }
        char text[200];
        std::snprintf(text, sizeof text, "claims the region of '%s' (%.0f%% of the smaller outline), whose evidence is "
                      "stronger (log10 NFA %.1f, %d inliers against %.1f, %d)", winner->object.c_str(), 100 * overlap,
                      winner->logNfa, winner->inliers, d.logNfa, d.inliers);
        reject(d, kStageArbitration, text);
        rejected.push_back(std::move(d));
    }
    detections = std::move(kept);
}

}  // namespace heft
