#include "hw/experiments/fig8_experiment.h"

#include "core/db/object_database.h"
#include "core/io/json_text.h"
#include "core/recog/comparison.h"
#include "hw/session/batch_teaching.h"
#include "hw/sim/fig8_scenes.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>

namespace heft::hw::experiments {

namespace {

namespace fs = std::filesystem;

struct Taught : sim::Fig8Object {
    SessionOutcome run;
};

std::string databasePath(const std::string& outDir, const char* name) { return (fs::path(outDir) / name).string(); }

// --out DIR: the three databases of the run, as `heft compare` and the window read them.
void writeDatabases(const Fig8Result& result, const Settings& settings, const SessionOutcome& armRun,
                    const std::vector<Taught>& objects, const std::vector<TaughtObject>& autoDb,
                    const std::vector<TaughtObject>& manualDb, const std::vector<db::TestImage>& testImages) {
    const std::string& outDir = result.options.outDir;
    std::string params = settings.json();
    db::ObjectDatabase a(databasePath(outDir, "auto.heftdb"), db::ObjectDatabase::Access::ReadWrite);
    using Others = db::ObjectDatabase::OtherSessions;
    const db::ObjectDatabase::StoredSession armSession{db::SessionKind::ArmTraining, "", armRun.source, params, armRun.frames, armRun.frameRate_hz};
    a.storeSession(armSession, armRun.snapshots, Others::Keep);
    for (size_t o = 0; o < autoDb.size(); ++o)
        a.storeSession({db::SessionKind::ObjectTeaching, autoDb[o].name, objects[o].run.source, params, objects[o].run.frames,
                        objects[o].run.frameRate_hz},
                       autoDb[o].snapshots, Others::Replace);
    db::ObjectDatabase m(databasePath(outDir, "manual.heftdb"), db::ObjectDatabase::Access::ReadWrite);
    // The same arm database: both databases are recognised with the arm as a negative.
    m.storeSession(armSession, armRun.snapshots, Others::Keep);
    for (const auto& t : manualDb)
        m.storeSession({db::SessionKind::Manual, t.name, "ground-truth segmentation of teaching frames", params, 0, 0}, t.snapshots,
                       Others::Replace);
    db::ObjectDatabase ts(databasePath(outDir, "testset.heftdb"), db::ObjectDatabase::Access::ReadWrite);
    for (const auto& img : testImages) ts.addTestImage(img);
    a.addExperiment("fig8", params, jsonText(toJson(result), -1));
}

// The manual baseline: six of the teaching snapshots, evenly spread, segmented by the truth.
std::vector<TaughtObject> manualBaseline(const Settings& settings, const std::vector<Taught>& objects, bool nativeRate,
                                         const std::shared_ptr<const sim::TextureSet>& textures, ExperimentProgress& progress) {
    std::vector<TaughtObject> manualDb;
    for (size_t o = 0; o < objects.size(); ++o) {
        auto rig = sim::fig8Rig(settings, objects[o], nativeRate, textures, settings.sim.seed);
        TaughtObject m{objects[o].name, {}};
        size_t have = objects[o].run.snapshots.size();
        for (int k = 0; k < kFig8ManualSnapshots && have > 0; ++k) {
            size_t at = size_t(k) * have / kFig8ManualSnapshots;
            if (!m.snapshots.empty() && m.snapshots.back().number == objects[o].run.snapshots[at].number) continue;
            m.snapshots.push_back(sim::fig8ManualSnapshot(settings, *rig, objects[o].run.snapshots[at]));
            progress.step(1 + int(objects.size()) + int(o) + 1);
            progress.line("fig8 manual segmentation: object " + std::to_string(o + 1) + ", snapshot " + std::to_string(k + 1));
        }
        manualDb.push_back(std::move(m));
    }
    return manualDb;
}

// The test scenes: each object among the clutter, partly occluded, the arm in view.
void renderTestScenes(const Settings& settings, const Fig8Options& options, const std::vector<Taught>& objects,
                      const std::shared_ptr<const sim::TextureSet>& textures, ExperimentProgress& progress,
                      std::vector<db::TestImage>& testImages, std::vector<TestFrame>& frames) {
    std::vector<sim::Fig8Object> fig8Objects(objects.begin(), objects.end());
    const int n = int(objects.size());
    for (size_t o = 0; o < objects.size(); ++o)
        for (int k = 0; k < options.scenes; ++k) {
            progress.stopIfAsked();
            testImages.push_back(sim::fig8TestScene(settings, fig8Objects, o, k, options.occlusion, options.nativeRate, textures));
            frames.push_back(prepareTestFrame(testImages.back(), settings.sift, settings.stereo));
            progress.step(1 + 2 * n + int(frames.size()));
            progress.line("fig8 test scenes: " + std::to_string(frames.size()) + "/" +
                          std::to_string(objects.size() * size_t(options.scenes)));
        }
}

// A point of the autonomous curve, as the command line prints it.
std::string curveLine(const Fig8Score& s) {
    char line[400];
    const TestSetScore& t = s.score;
    std::snprintf(line, sizeof line, "  %2d snapshots: detected %.3f [%.3f, %.3f], false %.4f; ratio test alone %.3f, false %.4f; "
                  "inliers alone %.3f (%zu database features)", s.snapshots, t.detected.mean, t.detected.lo, t.detected.hi,
                  t.falseRate, t.detectedRatioOnly.mean, t.falseRatioOnlyRate, t.detectedConfirmed.mean, s.databaseFeatures);
    return line;
}

std::string manualLine(const Fig8Score& s) {
    char line[400];
    const TestSetScore& t = s.score;
    std::snprintf(line, sizeof line, "  manual (%d snapshots): detected %.3f [%.3f, %.3f], false %.4f; ratio test alone %.3f, false %.4f "
                  "(%zu database features)", s.snapshots, t.detected.mean, t.detected.lo, t.detected.hi, t.falseRate,
                  t.detectedRatioOnly.mean, t.falseRatioOnlyRate, s.databaseFeatures);
    return line;
}

}  // namespace

void Fig8Options::validate() const {
    if (objects < 1) throw Error("--objects must be at least 1");
    if (snapshots < 1) throw Error("--snapshots must be at least 1");
    if (scenes < 1) throw Error("--scenes must be at least 1");
    if (!(occlusion >= 0 && occlusion <= 0.99))
        throw Error("--occlusion must be in [0, 0.99] of the target, got " + std::to_string(occlusion));
    if (!outDir.empty())
        for (const char* f : {"auto.heftdb", "manual.heftdb", "testset.heftdb"})
            if (fs::exists(fs::path(outDir) / f)) throw Error(databasePath(outDir, f) + " exists: fig8 writes fresh databases");
}

const TestSetScore& Fig8Result::autoFinal() const {
    static const TestSetScore none;
    return autonomous.empty() ? none : autonomous.back().score;
}

Fig8Result runFig8(const Fig8Options& options, const Settings& settings, const ExperimentHooks& hooks) {
    options.validate();
    if (!options.outDir.empty()) fs::create_directories(options.outDir);
    const int n = options.objects;
    auto textures = sim::loadTextures(settings.sim, sim::loadScene(settings.sim));
    ExperimentProgress progress(hooks, "fig8", 1 + n + n + n * options.scenes);  // arm, objects, manual snapshots, scenes
    std::vector<Taught> objects;
    std::vector<BatchObject> list;
    for (int i = 0; i < n; ++i) {
        Taught t;
        t.shape = i % 2 == 0 ? "cube" : "can", t.index = i, t.name = t.shape + " " + std::to_string(i);
        list.push_back({t.name, sim::fig8ObjectParams(settings, t), {}});
        objects.push_back(std::move(t));
    }
    BatchTeaching batch;
    batch.maxSnapshots = options.snapshots, batch.nativeRate = options.nativeRate, batch.textures = textures;
    batch.armLabel = "fig8 arm training";
    batch.label = [&](size_t o, size_t) { return "fig8 teach " + std::to_string(o + 1) + "/" + std::to_string(n); };
    BatchHooks batchHooks;
    batchHooks.run = [&](TeachingSession& session) { return progress.run(session); };
    batchHooks.before = [&](int k) { progress.step(k); };
    TaughtBatch taught = teachAll(settings, batch, list, batchHooks);
    for (int i = 0; i < n; ++i) objects[size_t(i)].run = std::move(taught.objects[size_t(i)].front());
    std::vector<TaughtObject> autoDb;
    for (const auto& t : objects) autoDb.push_back({t.name, t.run.snapshots});
    if (settings.refine.enabled && autoDb.size() > 1) refineAcrossObjects(autoDb, settings.refine);

    std::vector<TaughtObject> manualDb = manualBaseline(settings, objects, options.nativeRate, textures, progress);
    std::vector<db::TestImage> testImages;
    std::vector<TestFrame> frames;
    renderTestScenes(settings, options, objects, textures, progress, testImages, frames);

    Fig8Result result;
    result.options = options;
    result.testImages = frames.size();
    result.seed = settings.sim.seed;
    result.textures = settings.sim.textures.empty() ? "procedural" : settings.sim.textures;
    result.stereoMode = settings.stereo.mode;
    // The autonomous database's curve: recognised with its first 1, 2, ... snapshots per object.
    int most = 0;
    for (const auto& t : autoDb) most = std::max(most, int(t.snapshots.size()));
    for (int k = 1; k <= most; ++k) {
        progress.stopIfAsked();
        Recognizer rec(featureSetOf(autoDb, k, taught.armFeatures.descriptors), settings.recog);
        result.autonomous.push_back({k, rec.featureCount(), scoreTestSet(rec, frames)});
        progress.report(curveLine(result.autonomous.back()));
    }
    Recognizer manualRec(featureSetOf(manualDb, 0, taught.armFeatures.descriptors), settings.recog);
    result.manual = {kFig8ManualSnapshots, manualRec.featureCount(), scoreTestSet(manualRec, frames)};
    progress.report(manualLine(result.manual));
    progress.report("  paper: autonomous 0.65 after 18 snapshots, manual 0.56, no false matches");
    if (!options.outDir.empty()) {
        writeDatabases(result, settings, taught.arm, objects, autoDb, manualDb, testImages);
        for (const char* name : {"auto", "manual", "testset"})
            result.databases[name] = databasePath(options.outDir, (std::string(name) + ".heftdb").c_str());
    }
    return result;
}

nlohmann::json toJson(const Fig8Result& r) {
    nlohmann::json autoRows = nlohmann::json::array();
    for (const Fig8Score& s : r.autonomous) {
        nlohmann::json row = scoreJson(s.score);
        row["snapshots"] = s.snapshots;
        row["database_features"] = s.databaseFeatures;
        row.erase("per_object"), row.erase("confusion");
        autoRows.push_back(row);
    }
    nlohmann::json manual = scoreJson(r.manual.score);
    manual["snapshots"] = r.manual.snapshots;
    manual["database_features"] = r.manual.databaseFeatures;
    nlohmann::json doc = {{"experiment", "fig8"}, {"objects", r.options.objects}, {"scenes_per_object", r.options.scenes},
                          {"test_images", r.testImages}, {"occlusion", r.options.occlusion}, {"seed", r.seed},
                          {"textures", r.textures}, {"stereo_mode", r.stereoMode}, {"auto", autoRows}, {"manual", manual},
                          {"auto_final", scoreJson(r.autoFinal())},
                          {"manual_segmentation", "the simulator's ground-truth mask of the held object (the "
                                                  "labelling tool is the operator's way on real images)"},
                          {"paper", {{"auto", 0.65}, {"manual", 0.56}, {"false", 0.0}}}};
    if (!r.databases.empty()) doc["databases"] = r.databases;
    return doc;
}

}  // namespace heft::hw::experiments
