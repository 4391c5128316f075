// heft experiment table1|table2|table3: the evaluation of paper 1 (Tables 1-3) end to end on the
// simulated rig: train the arm database, teach N objects along the square path, score every
// snapshot feature against the simulator's ground truth, and print the table beside the paper's.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/experiment_aspects.h"
#include "app/experiment_fig8.h"
#include "app/experiment_live.h"
#include "app/json_file.h"
#include "app/cli_session.h"
#include "hw/session/batch_teaching.h"
#include "core/error.h"
#include "core/eval/paper_tables.h"
#include "core/io/atomic_file.h"
#include "core/teach/refiner.h"
#include "hw/sim/sim_rig.h"

#include <cstdio>
#include <fstream>
#include <optional>
#include <iostream>

namespace heft::app {

namespace {

using eval::PaperRow;
using eval::paperRows;
using Row = eval::TableRow;

// One row per snapshot feature: where it is, what it was labelled and why, and what it truly is.
void writeFeatureRows(std::ostream& out, const std::string& object, const hw::SessionOutcome& run) {
    for (size_t si = 0; si < run.snapshots.size(); ++si)
        for (size_t k = 0; k < run.snapshots[si].features.size(); ++k) {
            const SnapshotFeature& f = run.snapshots[si].features[k];
            std::string surface;
            for (const auto& sf : run.surfaces)
                if (sf.id == run.truthSurface[si][k]) surface = sf.name;
            out << '"' << object << "\"," << si << ',' << f.feature.left.pt.x << ',' << f.feature.left.pt.y << ','
                << f.feature.position_m.z() << ',' << f.feature.left.size << ',' << f.trajectoryId << ','
                << featureLabelName(f.label) << ',' << surfaceClassName(run.truth[si][k]) << ",\"" << surface << "\","
                << f.armRatio << ',' << f.armMatch << ',' << f.armShape << ',' << f.inWorkspace << ','
                << f.pathDistance_m << ',' << f.pathFrames << ',' << f.pathKept << ',' << f.trajectoryArmVotes << ','
                << f.trajectoryVotes << '\n';
        }
}

nlohmann::json countsJson(const eval::FeatureCounts& c) {
    return {{"true_arm", c.true_arm},
            {"true_object", c.true_object},
            {"false_arm", c.false_arm},
            {"false_object", c.false_object},
            {"object_precision", c.objectPrecision()},
            {"arm_precision", c.armPrecision()},
            {"false_object_on", {{"arm", c.false_object_on_arm},
                                 {"marker", c.false_object_on_marker},
                                 {"distractor", c.false_object_on_distractor},
                                 {"background", c.false_object_on_background}}}};
}

// Per-object averages, totals and each object's counts of every row.
nlohmann::json rowsJson(const std::vector<Row>& rows, const std::vector<TaughtObject>& objects, int n) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : rows) {
        nlohmann::json j = countsJson(r.total.scaled(1.0 / n));
        j["config"] = r.config;
        j["totals"] = countsJson(r.total);
        nlohmann::json per = nlohmann::json::array();
        for (size_t o = 0; o < r.perObject.size(); ++o) {
            nlohmann::json po = countsJson(r.perObject[o]);
            po["object"] = objects[o].name;
            per.push_back(po);
        }
        j["per_object"] = per;
        out.push_back(j);
    }
    return out;
}

nlohmann::json paperJson(const std::string& table) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : paperRows(table))
        out.push_back({{"config", p.config}, {"true_arm", p.ta}, {"true_object", p.to}, {"false_arm", p.fa},
                       {"false_object", p.fo}});
    return out;
}

void printTable(const std::string& table, const std::vector<Row>& rows, int n) {
    auto paper = paperRows(table);
    std::printf("\n%s: per-object averages over %d objects (paper: 10 objects)\n", table.c_str(), n);
    std::printf("  %-22s", "");
    for (const auto& r : rows) std::printf(" | %-21s", r.config.c_str());
    std::printf("\n  %-22s", "");
    for (size_t i = 0; i < rows.size(); ++i) std::printf(" | %9s %11s", "Heft", "paper");
    std::printf("\n");
    const char* names[] = {"True Arm Features", "True Object Features", "False Arm Features", "False Object Features"};
    for (int k = 0; k < 4; ++k) {
        std::printf("  %-22s", names[k]);
        for (size_t i = 0; i < rows.size(); ++i) {
            eval::FeatureCounts c = rows[i].total.scaled(1.0 / n);
            double mine[] = {c.true_arm, c.true_object, c.false_arm, c.false_object};
            double theirs[] = {paper[i].ta, paper[i].to, paper[i].fa, paper[i].fo};
            std::printf(" | %9.1f %11.0f", mine[k], theirs[k]);
        }
        std::printf("\n");
    }
    std::printf("  %-22s", "object precision");
    for (size_t i = 0; i < rows.size(); ++i)
        std::printf(" | %9.3f %11.3f", rows[i].total.objectPrecision(), paper[i].to / (paper[i].to + paper[i].fo));
    std::printf("\n  %-22s", "arm precision");
    for (size_t i = 0; i < rows.size(); ++i)
        std::printf(" | %9.3f %11.3f", rows[i].total.armPrecision(), paper[i].ta / (paper[i].ta + paper[i].fa));
    std::printf("\n");
}

// Tables 1-3: the arm trained, objects taught (cubes and cans in turn; table2 with a moving
// distractor, table3 with a marker), each feature scored against the simulator's truth.
int runPaperTable(const std::string& table, const Args& args, hw::Settings& settings) {
    int n = args.getInt("objects", 10);
    if (n < 1) throw Error("--objects must be at least 1");
    if (table == "table3" && n < 2) throw Error("table3 compares objects with each other: --objects must be at least 2");
    int snapshots = args.getInt("snapshots", 0);
    if (snapshots < 0) throw Error("--snapshots must not be negative (0: the whole square)");
    std::string jsonPath = args.require("json");
    std::optional<AtomicTextFile> csv;  // written whole at the end; the path is checked now
    if (args.has("features-csv")) {
        csv.emplace(args.require("features-csv"));
        csv->stream() << "object,snapshot,x_px,y_px,depth_m,size_px,trajectory,label,truth,surface,arm_ratio,arm_match,"
                "arm_shape,in_workspace,path_distance_m,path_frames,path_kept,trajectory_arm_votes,trajectory_votes\n";
    }
    installInterruptHandler();

    auto textures = hw::sim::loadTextures(settings.sim, hw::sim::loadScene(settings.sim));
    hw::BatchTeaching batch;
    batch.maxSnapshots = snapshots, batch.nativeRate = args.has("native-rate"), batch.scoreWithTruth = true, batch.textures = textures;
    batch.armLabel = table + " arm training";
    batch.label = [&](size_t o, size_t) { return table + " object " + std::to_string(o + 1) + "/" + std::to_string(n); };
    std::vector<hw::BatchObject> list;
    for (int i = 0; i < n; ++i) {
        hw::BatchObject object{"", settings.sim, {}};
        object.sim.object = i % 2 == 0 ? "cube" : "can";
        object.sim.object_index = i;
        object.sim.distractor = table == "table2";
        object.sim.marker = table == "table3";
        object.name = object.sim.object + " " + std::to_string(i);
        list.push_back(std::move(object));
    }
    hw::BatchHooks hooks;
    hooks.run = [](hw::TeachingSession& session) { return runCliSession(session); };
    hooks.before = [&](int k) { progressStep(k, n + 1); };  // sessions: the arm's, then one per object
    hw::TaughtBatch taught = hw::teachAll(settings, batch, list, hooks);
    const hw::SessionOutcome& armRun = taught.arm;
    const ArmFeatures& armFeatures = taught.armFeatures;

    std::vector<TaughtObject> objects;
    std::vector<std::vector<std::vector<SurfaceClass>>> truth;
    nlohmann::json sessions = nlohmann::json::array();
    double seconds = armRun.seconds;
    for (int i = 0; i < n; ++i) {
        hw::SessionOutcome& run = taught.objects[size_t(i)].front();
        const std::string& name = list[size_t(i)].name;
        sessions.push_back({{"object", name}, {"frames", run.frames}, {"snapshots", run.snapshots.size()},
                            {"seconds", run.seconds}, {"ms_per_frame", run.meanTimings.total_ms}});
        seconds += run.seconds;
        if (csv) writeFeatureRows(csv->stream(), name, run);
        objects.push_back({name, std::move(run.snapshots)});
        truth.push_back(std::move(run.truth));
    }

    RefineParams refine = settings.refine;
    refine.enabled = true;  // table3's second row
    eval::PaperTable scored = eval::scorePaperTable(table, objects, truth, refine);
    if (scored.refinement)
        std::fprintf(stderr, "refinement: %zu snapshot pairs compared, %zu object features marked arm\n",
                     scored.refinement->compared, scored.refinement->marked);
    const std::vector<Row>& rows = scored.rows;
    printTable(table, rows, n);

    nlohmann::json doc = {{"experiment", table},
                          {"objects", n},
                          {"snapshots_per_object", objects.empty() ? 0 : objects[0].snapshots.size()},
                          {"seed", settings.sim.seed},
                          {"textures", settings.sim.textures.empty() ? "procedural" : settings.sim.textures},
                          {"stereo_mode", settings.stereo.mode},
                          {"frame_rate_hz", armRun.frameRate_hz},
                          {"arm_speed_mps", armRun.armSpeed_mps},
                          {"arm_database_features", armFeatures.descriptors.rows},
                          {"rows", rowsJson(rows, objects, n)},
                          {"paper", paperJson(table)},
                          {"sessions", sessions},
                          {"seconds", seconds}};
    if (csv) csv->commit();
    writeJson(doc, jsonPath);
    std::printf("\n%d sessions in %.0f s -> %s\n", n + 1, seconds, jsonPath.c_str());
    return 0;
}

}  // namespace

int runExperiment(int argc, char** argv, const RgbdExperiments& rgbd) {
    Args args = argsFor("experiment", argc, argv, 1, 1);
    if (args.positional().size() != 1)
        throw Error("name one experiment: table1, table2, table3, fig8, aspects, rgbd, radial-shapes or live");
    std::string table = args.positional()[0];
    if (table != "table1" && table != "table2" && table != "table3" && table != "fig8" && table != "aspects" &&
        table != "rgbd" && table != "radial-shapes" && table != "live")
        throw Error("unknown experiment '" + table + "' (table1, table2, table3, fig8, aspects, rgbd, radial-shapes, live)");
    hw::Settings settings;
    // aspects: --turn-interval-frames is snapshot.turn_interval_frames by its old name.
    applySettings(settings, args, table == "aspects" ? std::vector<std::pair<std::string, std::string>>{
                                                           {"turn-interval-frames", "snapshot.turn_interval_frames"}}
                                                     : std::vector<std::pair<std::string, std::string>>{});
    if (table == "fig8") return runFig8(args, settings);
    if (table == "aspects") return runAspects(args, settings);
    if (table == "rgbd") return rgbd.rgbd(args, settings);
    if (table == "radial-shapes") return rgbd.radialShapes(args, settings);
    if (table == "live") return runLiveExperiment(args, settings);
    return runPaperTable(table, args, settings);
}

}  // namespace heft::app
