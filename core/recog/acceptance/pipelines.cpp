// Which acceptance tests each path runs, in order (cheap and telling first).
#include "core/recog/acceptance/acceptance_test.h"

#include <cstdio>

namespace heft {

AcceptanceTest enoughHomographyInliers();  // enough_homography_inliers.cpp
AcceptanceTest plausibleHomography();      // plausible_homography.cpp
AcceptanceTest homographyNotChance();      // homography_not_chance.cpp
AcceptanceTest enoughRigidInliers();       // enough_rigid_inliers.cpp
AcceptanceTest rigidNotChance();           // rigid_not_chance.cpp

std::span<const AcceptanceTest> imageAcceptanceTests() {
    static const AcceptanceTest tests[] = {enoughHomographyInliers(), plausibleHomography(), homographyNotChance()};
    return tests;
}

std::span<const AcceptanceTest> rigidAcceptanceTests() {
    static const AcceptanceTest tests[] = {enoughRigidInliers(), rigidNotChance()};
    return tests;
}

std::string chanceReason(const Detection& d, double maxLogNfa) {
    if (!(d.logNfa > maxLogNfa)) return {};
    char text[160];
    std::snprintf(text, sizeof text, "the inliers could be chance: %d of %d matches, log10 NFA %.1f > %.1f", d.inliers, d.viewMatches,
                  d.logNfa, maxLogNfa);
    return text;
}

bool runAcceptance(std::span<const AcceptanceTest> tests, Detection& d, const AcceptanceInput& in) {
    for (const AcceptanceTest& t : tests)
        if (std::string why = t.check(d, in); !why.empty()) {
            reject(d, t.name, std::move(why));
            return false;
        }
    return true;
}

}  // namespace heft
