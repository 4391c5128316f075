// heft experiment fig8: paper 1, Figure 8 on the simulated rig. The autonomous database grows
// snapshot by snapshot (up to 18 per object); the manual baseline is six snapshots per object
// segmented "by hand", which in the simulator is the ground-truth mask of the held object; both
// are scored on nine cluttered test scenes per object (the object held among other objects that
// partly occlude it, the arm in view) with the same recognizer.
#include "app/experiment_fig8.h"

#include "app/common.h"
#include "app/json_file.h"
#include "app/cli_session.h"
#include "hw/session/batch_teaching.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/test_set.h"
#include "hw/sim/fig8_scenes.h"

#include <cstdio>
#include <filesystem>

namespace heft::app {

namespace {

constexpr int kManualSnapshots = 6;
constexpr int kScenesPerObject = 9;

struct Taught : hw::sim::Fig8Object {
    hw::SessionOutcome run;
};

// --out DIR: the three databases of the run, as `heft compare` and the window read them.
void writeFig8Databases(const std::string& outDir, const hw::Settings& settings, const hw::SessionOutcome& armRun,
                        const std::vector<Taught>& objects, const std::vector<TaughtObject>& autoDb,
                        const std::vector<TaughtObject>& manualDb, const std::vector<db::TestImage>& testImages,
                        nlohmann::json& doc) {
    namespace fs = std::filesystem;
    std::string params = settings.json();
    db::ObjectDatabase a((fs::path(outDir) / "auto.heftdb").string(), db::ObjectDatabase::Access::ReadWrite);
    using Others = db::ObjectDatabase::OtherSessions;
    const db::ObjectDatabase::StoredSession armSession{db::SessionKind::ArmTraining, "", armRun.source, params, armRun.frames, armRun.frameRate_hz};
    a.storeSession(armSession, armRun.snapshots, Others::Keep);
    for (size_t o = 0; o < autoDb.size(); ++o)
        a.storeSession({db::SessionKind::ObjectTeaching, autoDb[o].name, objects[o].run.source, params, objects[o].run.frames,
                        objects[o].run.frameRate_hz},
                       autoDb[o].snapshots, Others::Replace);
    db::ObjectDatabase m((fs::path(outDir) / "manual.heftdb").string(), db::ObjectDatabase::Access::ReadWrite);
    // The same arm database: both databases are recognised with the arm as a negative.
    m.storeSession(armSession, armRun.snapshots, Others::Keep);
    for (const auto& t : manualDb)
        m.storeSession({db::SessionKind::Manual, t.name, "ground-truth segmentation of teaching frames", params, 0, 0}, t.snapshots,
                       Others::Replace);
    db::ObjectDatabase ts((fs::path(outDir) / "testset.heftdb").string(), db::ObjectDatabase::Access::ReadWrite);
    for (const auto& img : testImages) ts.addTestImage(img);
    a.addExperiment("fig8", params, jsonText(doc, -1));
    doc["databases"] = {{"auto", (fs::path(outDir) / "auto.heftdb").string()},
                        {"manual", (fs::path(outDir) / "manual.heftdb").string()},
                        {"testset", (fs::path(outDir) / "testset.heftdb").string()}};
}

// The manual baseline: six of the teaching snapshots, evenly spread, segmented by the truth.
std::vector<TaughtObject> manualBaseline(const hw::Settings& settings, const std::vector<Taught>& objects, bool nativeRate,
                                         const std::shared_ptr<const hw::sim::TextureSet>& textures, int n, int steps) {
    std::vector<TaughtObject> manualDb;
    for (size_t o = 0; o < objects.size(); ++o) {
        auto rig = hw::sim::fig8Rig(settings, objects[o], nativeRate, textures, settings.sim.seed);
        TaughtObject m{objects[o].name, {}};
        size_t have = objects[o].run.snapshots.size();
        for (int k = 0; k < kManualSnapshots && have > 0; ++k) {
            size_t at = size_t(k) * have / kManualSnapshots;
            if (!m.snapshots.empty() && m.snapshots.back().number == objects[o].run.snapshots[at].number) continue;
            m.snapshots.push_back(hw::sim::fig8ManualSnapshot(settings, *rig, objects[o].run.snapshots[at]));
            progressStep(1 + n + int(o) + 1, steps);
            progress("fig8 manual segmentation: object " + std::to_string(o + 1) + ", snapshot " + std::to_string(k + 1));
        }
        manualDb.push_back(std::move(m));
    }

    return manualDb;
}

// The test scenes: each object among the clutter, partly occluded, the arm in view.
void renderTestScenes(const hw::Settings& settings, const std::vector<Taught>& objects, int scenes, double occlusion, bool nativeRate,
                      const std::shared_ptr<const hw::sim::TextureSet>& textures, int n, int steps, std::vector<db::TestImage>& testImages,
                      std::vector<TestFrame>& frames) {
    std::vector<hw::sim::Fig8Object> fig8Objects(objects.begin(), objects.end());
    for (size_t o = 0; o < objects.size(); ++o)
        for (int k = 0; k < scenes; ++k) {
            if (interrupted()) throw Error("interrupted: fig8 was cancelled");
            testImages.push_back(hw::sim::fig8TestScene(settings, fig8Objects, o, k, occlusion, nativeRate, textures));
            frames.push_back(prepareTestFrame(testImages.back(), settings.sift, settings.stereo));
            progressStep(1 + 2 * n + int(frames.size()), steps);
            progress("fig8 test scenes: " + std::to_string(frames.size()) + "/" + std::to_string(objects.size() * size_t(scenes)));
        }
}

// The autonomous database's curve: recognised with its first 1, 2, ... snapshots per object;
// `last` the score with all of them.
nlohmann::json autoCurve(const hw::Settings& settings, const std::vector<TaughtObject>& autoDb, const ArmFeatures& armFeatures,
                         const std::vector<TestFrame>& frames, TestSetScore& last) {
    nlohmann::json autoRows = nlohmann::json::array();
    int most = 0;
    for (const auto& t : autoDb) most = std::max(most, int(t.snapshots.size()));
    for (int k = 1; k <= most; ++k) {
        Recognizer rec(featureSetOf(autoDb, k, armFeatures.descriptors), settings.recog);
        TestSetScore s = scoreTestSet(rec, frames);
        nlohmann::json row = scoreJson(s);
        row["snapshots"] = k;
        row["database_features"] = rec.featureCount();
        row.erase("per_object"), row.erase("confusion");
        autoRows.push_back(row);
        std::printf("  %2d snapshots: detected %.3f [%.3f, %.3f], false %.4f; ratio test alone %.3f, false %.4f; "
                    "inliers alone %.3f (%zu database features)\n", k, s.detected.mean, s.detected.lo, s.detected.hi,
                    s.falseRate, s.detectedRatioOnly.mean, s.falseRatioOnlyRate, s.detectedConfirmed.mean, rec.featureCount());
        last = s;
    }
    return autoRows;
}

}  // namespace

int runFig8(const Args& args, hw::Settings& settings) {
    int n = args.getInt("objects", 10);
    if (n < 1) throw Error("--objects must be at least 1");
    int snapshots = args.getInt("snapshots", hw::sim::kSnapshotsPerPath);
    if (snapshots < 1) throw Error("--snapshots must be at least 1");
    int scenes = args.getInt("scenes", kScenesPerObject);
    if (scenes < 1) throw Error("--scenes must be at least 1");
    bool nativeRate = args.has("native-rate");
    // The fraction of the target hidden: 0 to 0.99 (all of it hidden leaves nothing to find).
    double occlusion = args.getDouble("occlusion", 0.3, 0, 0.99, "of the target");
    std::string jsonPath = args.require("json");
    std::string outDir = args.get("out", "");
    if (!outDir.empty()) {
        std::filesystem::create_directories(outDir);
        for (const char* f : {"auto.heftdb", "manual.heftdb", "testset.heftdb"})
            if (std::filesystem::exists(std::filesystem::path(outDir) / f))
                throw Error((std::filesystem::path(outDir) / f).string() + " exists: fig8 writes fresh databases");
    }
    installInterruptHandler();
    auto textures = hw::sim::loadTextures(settings.sim, hw::sim::loadScene(settings.sim));

    const int steps = 1 + n + n + n * scenes;  // arm, objects taught, manual snapshots, test scenes
    std::vector<Taught> objects;
    std::vector<hw::BatchObject> list;
    for (int i = 0; i < n; ++i) {
        Taught t;
        t.shape = i % 2 == 0 ? "cube" : "can", t.index = i, t.name = t.shape + " " + std::to_string(i);
        list.push_back({t.name, hw::sim::fig8ObjectParams(settings, t), {}});
        objects.push_back(std::move(t));
    }
    hw::BatchTeaching batch;
    batch.maxSnapshots = snapshots, batch.nativeRate = nativeRate, batch.textures = textures;
    batch.armLabel = "fig8 arm training";
    batch.label = [&](size_t o, size_t) { return "fig8 teach " + std::to_string(o + 1) + "/" + std::to_string(n); };
    hw::BatchHooks hooks;
    hooks.run = [](hw::TeachingSession& session) { return runCliSession(session); };
    hooks.before = [&](int k) { progressStep(k, steps); };
    hw::TaughtBatch taught = hw::teachAll(settings, batch, list, hooks);
    const hw::SessionOutcome& armRun = taught.arm;
    const ArmFeatures& armFeatures = taught.armFeatures;
    for (int i = 0; i < n; ++i) objects[size_t(i)].run = std::move(taught.objects[size_t(i)].front());
    std::vector<TaughtObject> autoDb;
    for (const auto& t : objects) autoDb.push_back({t.name, t.run.snapshots});
    if (settings.refine.enabled && autoDb.size() > 1) refineAcrossObjects(autoDb, settings.refine);

    std::vector<TaughtObject> manualDb = manualBaseline(settings, objects, nativeRate, textures, n, steps);

    std::vector<db::TestImage> testImages;
    std::vector<TestFrame> frames;
    renderTestScenes(settings, objects, scenes, occlusion, nativeRate, textures, n, steps, testImages, frames);
    progressDone();

    TestSetScore last;
    nlohmann::json autoRows = autoCurve(settings, autoDb, armFeatures, frames, last);
    Recognizer manualRec(featureSetOf(manualDb, 0, armFeatures.descriptors), settings.recog);
    TestSetScore manual = scoreTestSet(manualRec, frames);
    std::printf("  manual (%d snapshots): detected %.3f [%.3f, %.3f], false %.4f; ratio test alone %.3f, false %.4f "
                "(%zu database features)\n", kManualSnapshots, manual.detected.mean, manual.detected.lo, manual.detected.hi,
                manual.falseRate, manual.detectedRatioOnly.mean, manual.falseRatioOnlyRate,
                manualRec.featureCount());
    std::printf("  paper: autonomous 0.65 after 18 snapshots, manual 0.56, no false matches\n");

    nlohmann::json manualJson = scoreJson(manual);
    manualJson["snapshots"] = kManualSnapshots;
    manualJson["database_features"] = manualRec.featureCount();
    nlohmann::json doc = {{"experiment", "fig8"}, {"objects", n}, {"scenes_per_object", scenes},
                          {"test_images", frames.size()}, {"occlusion", occlusion}, {"seed", settings.sim.seed},
                          {"textures", settings.sim.textures.empty() ? "procedural" : settings.sim.textures},
                          {"stereo_mode", settings.stereo.mode}, {"auto", autoRows}, {"manual", manualJson},
                          {"auto_final", scoreJson(last)},
                          {"manual_segmentation", "the simulator's ground-truth mask of the held object (the "
                                                  "labelling tool is the operator's way on real images)"},
                          {"paper", {{"auto", 0.65}, {"manual", 0.56}, {"false", 0.0}}}};
    if (!outDir.empty()) writeFig8Databases(outDir, settings, armRun, objects, autoDb, manualDb, testImages, doc);
    writeJson(doc, jsonPath);
    std::printf("fig8: %d objects, %zu test images -> %s\n", n, frames.size(), jsonPath.c_str());
    return 0;
}

}  // namespace heft::app
