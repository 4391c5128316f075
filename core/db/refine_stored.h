#pragma once
// Cross-object refinement (paper 1, section 3.6) over everything a database holds, written back
// in one transaction: the one implementation the teaching session and the window's Refine use.
// Planned first and applied second, so that an operator can see what it would relabel (per
// object) before anything is written.
#include "core/teach/refiner.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace heft::db {

class ObjectDatabase;

struct StoredRefinement {
    size_t objects = 0;
    RefineReport report;
};

// What refinement would do to one object: of its object features, how many go to the arm.
struct ObjectRelabelling {
    std::string object;
    size_t objectFeatures = 0;  // labelled object before refinement
    size_t toArm = 0;
};

struct RefinementPlan {
    StoredRefinement summary;
    std::vector<ObjectRelabelling> perObject;  // in the database's order
    std::vector<TaughtObject> before, after;   // the labels as read, and as refinement leaves them
};

// Nothing when the database holds fewer than two taught objects. Reads, never writes.
std::optional<RefinementPlan> planRefinement(const ObjectDatabase& database, const RefineParams& params);

// Writes the plan's labels in one transaction. Refused (heft::Error, nothing written) when the
// database's labels are no longer those the plan was made from (a review saved in between).
void applyRefinement(ObjectDatabase& database, const RefinementPlan& plan);

// Plans and applies at once. `cancelled`, asked once the comparison is done, keeps the database
// unchanged (heft::Error).
std::optional<StoredRefinement> refineStoredObjects(ObjectDatabase& database, const RefineParams& params,
                                                    const std::function<bool()>& cancelled = {});

}  // namespace heft::db
