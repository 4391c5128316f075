#include "core/db/refine_stored.h"

#include "core/db/object_database.h"
#include "core/error.h"

namespace heft::db {

std::optional<StoredRefinement> refineStoredObjects(ObjectDatabase& database, const RefineParams& params,
                                                    const std::function<bool()>& cancelled) {
    std::vector<TaughtObject> objects = database.taughtObjects();
    if (objects.size() < 2) return std::nullopt;
    StoredRefinement out;
    out.objects = objects.size();
    out.report = refineAcrossObjects(objects, params);
    if (cancelled && cancelled()) throw Error("refinement cancelled: the database is unchanged");
    database.updateLabels(objects);
    return out;
}

}  // namespace heft::db
