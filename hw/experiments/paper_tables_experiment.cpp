#include "hw/experiments/paper_tables_experiment.h"

#include "core/io/atomic_file.h"
#include "hw/session/batch_teaching.h"
#include "hw/sim/sim_rig.h"

#include <nlohmann/json.hpp>

#include <optional>

namespace heft::hw::experiments {

namespace {

// One row per snapshot feature: where it is, what it was labelled and why, and what it truly is.
void writeFeatureRows(std::ostream& out, const std::string& object, const SessionOutcome& run) {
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
                << f.trajectoryVotes << ',' << f.pathByGripper << '\n';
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

}  // namespace

void PaperTableOptions::validate() const {
    if (table != "table1" && table != "table2" && table != "table3")
        throw Error("unknown table '" + table + "' (table1, table2, table3)");
    if (objects < 1) throw Error("--objects must be at least 1");
    if (table == "table3" && objects < 2) throw Error("table3 compares objects with each other: --objects must be at least 2");
    if (snapshots < 0) throw Error("--snapshots must not be negative (0: the whole square)");
}

PaperTableResult runPaperTable(const PaperTableOptions& options, const Settings& settings, const ExperimentHooks& hooks) {
    options.validate();
    const std::string& table = options.table;
    const int n = options.objects;
    std::optional<AtomicTextFile> csv;  // written whole at the end; the path is checked now
    if (!options.featuresCsv.empty()) {
        csv.emplace(options.featuresCsv);
        csv->stream() << "object,snapshot,x_px,y_px,depth_m,size_px,trajectory,label,truth,surface,arm_ratio,arm_match,"
                "arm_shape,in_workspace,path_distance_m,path_frames,path_kept,trajectory_arm_votes,trajectory_votes,"
                "path_by_gripper\n";
    }
    ExperimentProgress progress(hooks, table, n + 1);  // sessions: the arm's, then one per object

    BatchTeaching batch;
    batch.maxSnapshots = options.snapshots, batch.nativeRate = options.nativeRate, batch.scoreWithTruth = true;
    batch.textures = sim::loadTextures(settings.sim, sim::loadScene(settings.sim));
    batch.armLabel = table + " arm training";
    batch.label = [&](size_t o, size_t) { return table + " object " + std::to_string(o + 1) + "/" + std::to_string(n); };
    std::vector<BatchObject> list;
    for (int i = 0; i < n; ++i) {
        BatchObject object{"", settings.sim, {}};
        object.sim.object = i % 2 == 0 ? "cube" : "can";
        object.sim.object_index = i;
        object.sim.distractor = table == "table2";
        object.sim.marker = table == "table3";
        object.name = object.sim.object + " " + std::to_string(i);
        list.push_back(std::move(object));
    }
    BatchHooks batchHooks;
    batchHooks.run = [&](TeachingSession& session) { return progress.run(session); };
    batchHooks.before = [&](int k) { progress.step(k); };
    TaughtBatch taught = teachAll(settings, batch, list, batchHooks);

    PaperTableResult result;
    result.options = options;
    result.seed = settings.sim.seed;
    result.textures = settings.sim.textures.empty() ? "procedural" : settings.sim.textures;
    result.stereoMode = settings.stereo.mode;
    result.frameRate_hz = taught.arm.frameRate_hz, result.armSpeed_mps = taught.arm.armSpeed_mps;
    result.armDatabaseFeatures = taught.armFeatures.descriptors.rows;
    result.seconds = taught.arm.seconds;
    std::vector<TaughtObject> objects;
    std::vector<std::vector<std::vector<SurfaceClass>>> truth;
    for (int i = 0; i < n; ++i) {
        SessionOutcome& run = taught.objects[size_t(i)].front();
        const std::string& name = list[size_t(i)].name;
        result.sessions.push_back({name, run.frames, run.snapshots.size(), run.seconds, run.meanTimings.total_ms});
        result.seconds += run.seconds;
        if (csv) writeFeatureRows(csv->stream(), name, run);
        result.objectNames.push_back(name);
        objects.push_back({name, std::move(run.snapshots)});
        truth.push_back(std::move(run.truth));
    }
    result.snapshotsPerObject = objects.empty() ? 0 : objects[0].snapshots.size();

    RefineParams refine = settings.refine;
    refine.enabled = true;  // table3's second row
    eval::PaperTable scored = eval::scorePaperTable(table, objects, truth, refine);
    result.rows = std::move(scored.rows);
    result.refinement = scored.refinement;
    if (csv) csv->commit();
    return result;
}

nlohmann::json toJson(const PaperTableResult& r) {
    const int n = r.options.objects;
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& row : r.rows) {
        nlohmann::json j = countsJson(row.total.scaled(1.0 / n));  // per-object averages
        j["config"] = row.config;
        j["totals"] = countsJson(row.total);
        nlohmann::json per = nlohmann::json::array();
        for (size_t o = 0; o < row.perObject.size(); ++o) {
            nlohmann::json po = countsJson(row.perObject[o]);
            po["object"] = r.objectNames[o];
            per.push_back(po);
        }
        j["per_object"] = per;
        rows.push_back(j);
    }
    nlohmann::json paper = nlohmann::json::array();
    for (const auto& p : eval::paperRows(r.options.table))
        paper.push_back({{"config", p.config}, {"true_arm", p.ta}, {"true_object", p.to}, {"false_arm", p.fa},
                         {"false_object", p.fo}});
    nlohmann::json sessions = nlohmann::json::array();
    for (const auto& s : r.sessions)
        sessions.push_back({{"object", s.object}, {"frames", s.frames}, {"snapshots", s.snapshots},
                            {"seconds", s.seconds}, {"ms_per_frame", s.msPerFrame}});
    return {{"experiment", r.options.table},
            {"objects", n},
            {"snapshots_per_object", r.snapshotsPerObject},
            {"seed", r.seed},
            {"textures", r.textures},
            {"stereo_mode", r.stereoMode},
            {"frame_rate_hz", r.frameRate_hz},
            {"arm_speed_mps", r.armSpeed_mps},
            {"arm_database_features", r.armDatabaseFeatures},
            {"rows", rows},
            {"paper", paper},
            {"sessions", sessions},
            {"seconds", r.seconds}};
}

}  // namespace heft::hw::experiments
