#include "core/eval/paper_tables.h"

namespace heft::eval {

std::vector<PaperRow> paperRows(const std::string& table) {
    if (table == "table1") return {{"baseline", 328, 378, 8, 40}};
    if (table == "table2") return {{"filtering disabled", 289, 312, 3, 366}, {"filtering enabled", 289, 282, 6, 38}};
    return {{"refinement disabled", 253, 446, 1, 380}, {"refinement enabled", 581, 494, 6, 72}};
}

TableRow scoreTableRow(const std::string& config, const std::vector<TaughtObject>& objects,
                       const std::vector<std::vector<std::vector<SurfaceClass>>>& truth, const Labeller& label) {
    TableRow row{config, {}, {}};
    for (size_t o = 0; o < objects.size(); ++o) {
        FeatureCounts c;
        for (size_t s = 0; s < objects[o].snapshots.size(); ++s) c.add(countFeatures(objects[o].snapshots[s], truth[o][s], label));
        row.perObject.push_back(c);
        row.total.add(c);
    }
    return row;
}

PaperTable scorePaperTable(const std::string& table, std::vector<TaughtObject>& objects,
                           const std::vector<std::vector<std::vector<SurfaceClass>>>& truth, const RefineParams& refine) {
    auto asLabelled = [](const SnapshotFeature& f) { return f.label; };
    PaperTable out;
    if (table == "table1") {
        out.rows.push_back(scoreTableRow("baseline", objects, truth, asLabelled));
    } else if (table == "table2") {
        out.rows.push_back(scoreTableRow("filtering disabled", objects, truth, [](const SnapshotFeature& f) { return labelWith(f, false); }));
        out.rows.push_back(scoreTableRow("filtering enabled", objects, truth, [](const SnapshotFeature& f) { return labelWith(f, true); }));
    } else {
        out.rows.push_back(scoreTableRow("refinement disabled", objects, truth, asLabelled));
        out.refinement = refineAcrossObjects(objects, refine);
        out.rows.push_back(scoreTableRow("refinement enabled", objects, truth, asLabelled));
    }
    return out;
}

}  // namespace heft::eval
