#pragma once
// Cross-object refinement (paper 1, section 3.6) over everything a database holds, written back
// in one transaction: the one implementation the teaching session and the window's Refine use.
#include "core/teach/refiner.h"

#include <functional>
#include <optional>

namespace heft::db {

class ObjectDatabase;

struct StoredRefinement {
    size_t objects = 0;
    RefineReport report;
};

// Nothing (and nothing written) when the database holds fewer than two taught objects.
// `cancelled`, asked once the comparison is done, keeps the database unchanged (heft::Error).
std::optional<StoredRefinement> refineStoredObjects(ObjectDatabase& database, const RefineParams& params,
                                                    const std::function<bool()>& cancelled = {});

}  // namespace heft::db
