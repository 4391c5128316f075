// A contrario for a rigid transform (rigid_chance.h): the fit measured d.logNfa against the
// scene's own chances; accepted at recog.max_log_nfa.
#include "core/recog/acceptance/acceptance_test.h"

#include <cstdio>

namespace heft {

AcceptanceTest rigidNotChance() {
    return {"rigid_not_chance", {"recog.ransac_m", "recog.max_log_nfa"}, [](Detection& d, const AcceptanceInput& in) {
                if (!(d.logNfa > in.params.max_log_nfa)) return std::string();
                char text[160];
                std::snprintf(text, sizeof text, "the inliers could be chance: %d of %d matches, log10 NFA %.1f > %.1f",
                              d.inliers, d.viewMatches, d.logNfa, in.params.max_log_nfa);
                return std::string(text);
            }};
}

}  // namespace heft
