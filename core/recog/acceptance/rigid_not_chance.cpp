// A contrario for a rigid transform (rigid_chance.h): the fit measured d.logNfa against the
// scene's own chances; accepted at recog.max_log_nfa.
#include "core/recog/acceptance/acceptance_test.h"

namespace heft {

AcceptanceTest rigidNotChance() {
    return {"rigid_not_chance", {"recog.ransac_m", "recog.max_log_nfa"}, [](Detection& d, const AcceptanceInput& in) {
                return chanceReason(d, in.params.max_log_nfa);
            }};
}

}  // namespace heft
