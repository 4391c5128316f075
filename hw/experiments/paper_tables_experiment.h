#pragma once
// Paper 1's Tables 1-3 end to end on the simulated rig: the arm database trained, N objects
// taught along the square (cubes and cans in turn; table2 with a moving distractor, table3 with a
// marker), every snapshot feature scored against the simulator's truth, beside the paper's rows.
// `heft experiment table1|table2|table3` and the window's Experiments menu run this one function.
#include "core/eval/paper_tables.h"
#include "hw/experiments/experiment_hooks.h"
#include "hw/settings.h"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace heft::hw::experiments {

struct PaperTableOptions {
    std::string table = "table1";  // table1, table2 or table3
    int objects = 10;              // the paper: 10
    int snapshots = 0;             // per object (0: the whole square, 18)
    bool nativeRate = false;       // teach at the camera's rate, not the paper's snapshot rate
    std::string featuresCsv;       // every snapshot feature as a CSV row ("": none)
    void validate() const;         // heft::Error naming the option
};

struct SessionSummary {
    std::string object;
    int64_t frames = 0;
    size_t snapshots = 0;
    double seconds = 0, msPerFrame = 0;
};

struct PaperTableResult {
    PaperTableOptions options;
    size_t snapshotsPerObject = 0;
    int seed = 0;
    std::string textures, stereoMode;
    double frameRate_hz = 0, armSpeed_mps = 0;
    int armDatabaseFeatures = 0;
    std::vector<std::string> objectNames;
    std::vector<eval::TableRow> rows;  // the paper's configurations in its order, summed over objects
    std::optional<RefineReport> refinement;  // table3's second row
    std::vector<SessionSummary> sessions;    // one per object
    double seconds = 0;                      // every session, the arm's too
};

PaperTableResult runPaperTable(const PaperTableOptions& options, const Settings& settings, const ExperimentHooks& hooks = {});

// The result as `heft experiment` writes it (its keys are a public contract).
nlohmann::json toJson(const PaperTableResult& result);

}  // namespace heft::hw::experiments
