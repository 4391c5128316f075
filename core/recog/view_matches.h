#pragma once
// Candidate views (a recognition stage): of one object's matches, those to the learned view with
// the most of them (rank 0), the next (rank 1), ...: each geometric fit is tried on one view.
#include "core/recog/verification.h"

#include <cstdint>
#include <span>
#include <vector>

namespace heft {

// Empty, with *view untouched, when fewer than rank + 1 views have matches.
std::vector<Correspondence> viewMatches(const std::vector<Correspondence>& all, std::span<const int64_t> snapshotOf, int rank,
                                        int64_t* view);

}  // namespace heft
