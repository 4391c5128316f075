#pragma once
// Cross-object refinement (paper 1, section 3.6). Every snapshot of one object is compared with
// randomly sampled snapshots of the other objects; an object feature whose nearest object feature
// in such a snapshot is closer than ratio x the second nearest is common to two objects, so it is
// taken to be a misclassified arm or background feature and marked arm. The strict variant asks
// for matches in snapshots of several different objects (for objects that share some features).
//
// The ratio alone is not enough when every snapshot is compared with every snapshot of nine
// other objects: a snapshot holds a few dozen object features, so the nearest of them is now and
// then well ahead of the second by chance, and over 162 comparisons most true object features
// would meet such a chance match once. A feature common to two objects is the same physical
// thing seen again, so it must also be as close as the tracker asks a feature seen again to be.
#include "core/params.h"
#include "core/teach/snapshot.h"

#include <string>
#include <vector>

namespace heft {

#define HEFT_REFINE_PARAMS(X)                                                                                  \
    X(bool, enabled, false, noLimit(), "", "teach: refine every stored object against the others after teaching (Table 3)") \
    X(double, ratio, 0.8, aboveUpTo(0, 1), "1", "Lowe's ratio for a feature common to two snapshots")                          \
    X(double, max_distance, 250.0, inRange(0, 1024), "SIFT units",                                                              \
      "A common feature is also this close (the paper's tracking threshold; 0: the ratio alone, as the paper) [bound: SIFT descriptors of norm 512 lie at most 725 apart]")      \
    X(int, sampled_snapshots, 0, inRange(0, 1000000), "count", "Snapshots of other objects compared with each snapshot (0: all) [bound: more snapshots than a database holds]")  \
    X(int, min_objects, 1, inRange(1, 1000000), "count", "Mark a feature only when it matches snapshots of this many other objects [bound: more objects than a database holds]") \
    X(int, seed, 1, noLimit(), "", "Seed of the snapshot sampling")

struct RefineParams {
    HEFT_REFINE_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "refine.");
    void validate() const;
};

struct TaughtObject {
    std::string name;
    std::vector<Snapshot> snapshots;
    // Indices of the snapshots that begin another grasp (the object set down and gripped again:
    // a new teaching session); the snapshots before the first are the first grasp's.
    std::vector<size_t> graspStarts = {};
};

struct RefineReport {
    size_t compared = 0;  // snapshot pairs compared
    size_t marked = 0;    // object features marked arm
};

// Sets refinedAway on the object features that match other objects and relabels them arm.
// Decisions are made on the labels before refinement, so the order of objects does not matter.
RefineReport refineAcrossObjects(std::vector<TaughtObject>& objects, const RefineParams& params);

}  // namespace heft
