// heft experiment NAME: the experiments of hw/experiments (Tables 1-3, Figure 8, aspects), RGB-D
// (heft-full) and the live experiment, each run with the command line's hooks, its table printed
// beside the paper's and its result written as JSON.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/experiment_aspects.h"
#include "app/experiment_cli.h"
#include "app/experiment_fig8.h"
#include "app/experiment_live.h"
#include "app/json_file.h"
#include "core/error.h"
#include "hw/experiments/paper_tables_experiment.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace heft::app {

namespace {

using eval::paperRows;
using Row = eval::TableRow;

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

// --textures A,B,C: the texture folders of a sweep (one: no sweep).
std::vector<std::string> textureSets(const std::string& textures) {
    std::vector<std::string> sets;
    std::stringstream in(textures);
    for (std::string t; std::getline(in, t, ',');)
        if (!t.empty()) sets.push_back(t);
    return sets;
}

// Tables 1-3 (hw/experiments/paper_tables_experiment.h), printed beside the paper's. With several
// texture folders (--textures A,B,C) each is one run on the same seed, its table printed and its
// rows reported, so that how teaching holds on other backgrounds is one command.
int runPaperTable(const std::string& table, const Args& args, hw::Settings& settings) {
    hw::experiments::PaperTableOptions o;
    o.table = table;
    o.objects = args.getInt("objects", 10);
    o.snapshots = args.getInt("snapshots", 0);
    o.nativeRate = args.has("native-rate");
    if (args.has("features-csv")) o.featuresCsv = args.require("features-csv");
    o.validate();
    const std::string jsonPath = args.require("json");
    const std::vector<std::string> sets = textureSets(settings.sim.textures);
    const bool isSweep = sets.size() > 1;
    if (isSweep && !o.featuresCsv.empty()) throw Error("--features-csv takes one texture folder, not a sweep of " + std::to_string(sets.size()));
    if (isSweep)  // every folder before the first run: a sweep takes minutes
        for (const std::string& set : sets)
            if (!std::filesystem::is_directory(set)) throw Error("--textures: " + set + " is not a folder");
    nlohmann::json sweep = nlohmann::json::array(), summary = nlohmann::json::array();
    double seconds = 0;
    for (const std::string& set : isSweep ? sets : std::vector<std::string>{settings.sim.textures}) {
        if (isSweep) settings.registry().set("sim.textures", set), std::printf("\ntextures %s\n", set.c_str());
        hw::experiments::PaperTableResult r = hw::experiments::runPaperTable(o, settings, cliExperimentHooks());
        if (r.refinement)
            std::fprintf(stderr, "refinement: %zu snapshot pairs compared, %zu object features marked arm\n",
                         r.refinement->compared, r.refinement->marked);
        printTable(table, r.rows, o.objects);
        seconds += r.seconds;
        sweep.push_back(hw::experiments::toJson(r));
        for (const auto& row : r.rows)
            summary.push_back({{"textures", r.textures}, {"config", row.config}, {"object_precision", row.total.objectPrecision()},
                               {"arm_precision", row.total.armPrecision()}});
    }
    // One folder: the run's own JSON, as before; a sweep: each run's under "sweep", and a row per
    // folder and configuration.
    writeJson(isSweep ? nlohmann::json{{"experiment", table}, {"texture_sets", sets}, {"seed", settings.sim.seed},
                                               {"sweep", sweep}, {"summary", summary}, {"seconds", seconds}}
                              : sweep.front(),
              jsonPath);
    std::printf("\n%zu sessions in %.0f s -> %s\n", size_t(o.objects + 1) * sweep.size(), seconds, jsonPath.c_str());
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
