#pragma once
// Paper 1's Tables 1-3: each configuration's feature counts over the taught objects, scored by the
// ground truth's surface under every snapshot feature, and the paper's own figures beside them.
#include "core/eval/feature_counts.h"
#include "core/teach/refiner.h"

#include <optional>
#include <string>
#include <vector>

namespace heft::eval {

struct TableRow {
    std::string config;
    FeatureCounts total;  // summed over objects
    std::vector<FeatureCounts> perObject;
};

// Sushkov & Sammut (2011), Tables 1-3: per-object averages over 10 objects, 18 snapshots each.
struct PaperRow {
    const char* config;
    double ta, to, fa, fo;  // true arm, true object, false arm, false object
};
std::vector<PaperRow> paperRows(const std::string& table);  // table1, table2 or table3

// truth[o][s][f]: the true surface class of feature f of snapshot s of object o.
TableRow scoreTableRow(const std::string& config, const std::vector<TaughtObject>& objects,
                       const std::vector<std::vector<std::vector<SurfaceClass>>>& truth, const Labeller& label);

struct PaperTable {
    std::vector<TableRow> rows;             // the paper's configurations, in its order
    std::optional<RefineReport> refinement; // table3: what the refinement did
};
// The rows of table1 (baseline), table2 (motion filter off, on: the same sessions relabelled) or
// table3 (refinement off, then on: `objects` are refined in place with `refine`).
PaperTable scorePaperTable(const std::string& table, std::vector<TaughtObject>& objects,
                           const std::vector<std::vector<std::vector<SurfaceClass>>>& truth, const RefineParams& refine);

}  // namespace heft::eval
