#pragma once
// The real-robot job proven on the network rig: it starts its own `heft sim-serve` processes with
// the faults of real devices, calibrates the hand-eye, trains the arm and teaches the cube live
// (each motion asked for), runs the same sessions in-process on the same seed, compares them,
// and closes with the pick check (pick_check.h). `heft experiment live` runs it.
#include "hw/experiments/experiment_hooks.h"
#include "hw/experiments/pick_check.h"
#include "hw/settings.h"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace heft::hw::experiments {

// The contract's faults: 80 ms latency, 10 ms jitter, 5% dropped frames, 0.5 s clock offset.
struct LiveFaults {
    double latency_ms = 80, jitter_ms = 10, drop = 0.05, clockOffset_s = 0.5;
    std::vector<std::string> options() const;  // as `heft sim-serve` takes them
};

struct LiveOptions {
    std::string heft;                            // the executable that serves the rigs (`heft sim-serve`)
    std::vector<std::string> servedAssignments;  // parameters the served rigs run with ("name=value")
    std::vector<std::string> motions{"square", "all-aspect"};
    int poses = 0;                 // of the hand-eye calibration (0: its plan's own)
    int placements = 20;           // of the pick check (0: none)
    std::string database, handEye; // both: only the pick check, on what was taught before
    double maxYaw_deg = 180;       // with database: how far the placements turn
    std::string outDir;            // the experiment's folder (its databases, hand-eye file, logs)
    LiveFaults faults;
    void validate(const Settings& settings) const;  // heft::Error naming the option
};

struct HandEyeFigures {
    double truthError_mm = 0, truthError_deg = 0, residual_mm = 0, residual_deg = 0;
    int posesUsed = 0, posesSkipped = 0;
    std::string method;
};

// One motion taught live and in-process on the same seed.
struct LiveSessionComparison {
    std::string motion;
    double objectPrecision = 0, objectPrecisionInProcess = 0;
    size_t snapshots = 0, snapshotsInProcess = 0;
    int64_t frames = 0, processed = 0, dropped = 0;
    double estimatedOffset_s = 0, injectedOffset_s = 0;
};

struct LiveResult {
    LiveFaults faults;
    std::optional<HandEyeFigures> handEye;             // without database
    std::optional<std::vector<LiveSessionComparison>> sessions;  // without database
    std::optional<PickResult> pick;                    // with placements
    std::string out;
};

LiveResult runLiveExperiment(const LiveOptions& options, Settings& settings, const ExperimentHooks& hooks = {});
nlohmann::json toJson(const LiveResult& result);  // `heft experiment live`'s JSON

}  // namespace heft::hw::experiments
