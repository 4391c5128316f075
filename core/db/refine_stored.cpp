#include "core/db/refine_stored.h"

#include "core/db/object_database.h"
#include "core/error.h"

namespace heft::db {

namespace {

bool sameLabels(const std::vector<TaughtObject>& a, const std::vector<TaughtObject>& b) {
    if (a.size() != b.size()) return false;
    for (size_t o = 0; o < a.size(); ++o) {
        if (a[o].name != b[o].name || a[o].snapshots.size() != b[o].snapshots.size()) return false;
        for (size_t s = 0; s < a[o].snapshots.size(); ++s) {
            const auto &x = a[o].snapshots[s], &y = b[o].snapshots[s];
            if (x.id != y.id || x.features.size() != y.features.size()) return false;
            for (size_t i = 0; i < x.features.size(); ++i)
                if (x.features[i].label != y.features[i].label || x.features[i].operatorSet != y.features[i].operatorSet ||
                    x.features[i].refinedAway != y.features[i].refinedAway)
                    return false;
        }
    }
    return true;
}

}  // namespace

std::optional<RefinementPlan> planRefinement(const ObjectDatabase& database, const RefineParams& params) {
    RefinementPlan plan;
    plan.before = database.taughtObjects();
    if (plan.before.size() < 2) return std::nullopt;
    plan.after = plan.before;
    plan.summary.objects = plan.after.size();
    plan.summary.report = refineAcrossObjects(plan.after, params);
    for (size_t o = 0; o < plan.before.size(); ++o) {
        ObjectRelabelling r{plan.before[o].name};
        for (size_t s = 0; s < plan.before[o].snapshots.size(); ++s)
            for (size_t i = 0; i < plan.before[o].snapshots[s].features.size(); ++i) {
                const bool was = plan.before[o].snapshots[s].features[i].label == FeatureLabel::Object;
                r.objectFeatures += was;
                r.toArm += was && plan.after[o].snapshots[s].features[i].label == FeatureLabel::Arm;
            }
        plan.perObject.push_back(r);
    }
    return plan;
}

void applyRefinement(ObjectDatabase& database, const RefinementPlan& plan) {
    // Checked and written in one transaction: no other writer can come between.
    database.updateLabels(plan.after, [&] {
        if (!sameLabels(database.taughtObjects(), plan.before))
            throw Error(database.path() + " changed since the refinement was planned (a review saved, an object taught or "
                        "deleted): nothing written; run Refine again");
    });
}

std::optional<StoredRefinement> refineStoredObjects(ObjectDatabase& database, const RefineParams& params,
                                                    const std::function<bool()>& cancelled) {
    auto plan = planRefinement(database, params);
    if (!plan) return std::nullopt;
    if (cancelled && cancelled()) throw Error("refinement cancelled: the database is unchanged");
    database.updateLabels(plan->after);  // read and written by this call alone
    return plan->summary;
}

}  // namespace heft::db
