// heft experiment fig8: paper 1, Figure 8 on the simulated rig. The autonomous database grows
// snapshot by snapshot (up to 18 per object); the manual baseline is six snapshots per object
// segmented "by hand", which in the simulator is the ground-truth mask of the held object; both
// are scored on nine cluttered test scenes per object (the object held among other objects that
// partly occlude it, the arm in view) with the same recognizer.
#include "app/experiment_fig8.h"

#include "app/common.h"
#include "app/json_file.h"
#include "app/cli_session.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/eval/scorer.h"
#include "core/recog/test_set.h"
#include "hw/sim/sim_rig.h"

#include <cstdio>
#include <filesystem>
#include <random>

namespace heft::app {

namespace {

constexpr int kManualSnapshots = 6;
constexpr int kScenesPerObject = 9;

struct Taught {
    std::string name, shape;
    int index = 0;
    hw::SessionOutcome run;
};

hw::sim::SimParams objectParams(const hw::Settings& settings, const Taught& t) {
    hw::sim::SimParams p = settings.sim;
    p.object = t.shape, p.object_index = t.index, p.distractor = false, p.marker = false;
    return p;
}

// The label mask of a rendered frame: 0 background, 1 arm and gripper, 2 + k the k-th object.
cv::Mat labelMask(const GroundTruth& truth, const std::vector<Surface>& surfaces,
                  const std::map<uint16_t, int>& objectOfSurface) {
    std::map<uint16_t, uint8_t> value;
    for (const auto& s : surfaces) {
        if (s.cls == SurfaceClass::Arm || s.cls == SurfaceClass::Gripper || s.cls == SurfaceClass::Marker) value[s.id] = 1;
        auto it = objectOfSurface.find(s.id);
        if (it != objectOfSurface.end()) value[s.id] = uint8_t(2 + it->second);
    }
    return eval::Scorer::labelMask(truth, surfaces, value);
}

std::map<int, db::LabelClass> labelClasses(const std::vector<Taught>& objects) {
    std::map<int, db::LabelClass> c{{0, {"background", ""}}, {1, {"arm", ""}}};
    for (size_t k = 0; k < objects.size(); ++k) c[int(2 + k)] = {"object", objects[k].name};
    return c;
}

// A rig for one object at the teaching session's frame rate, its motion running.
std::unique_ptr<hw::sim::SimRig> rigFor(const hw::Settings& settings, const Taught& t, bool nativeRate,
                                        std::shared_ptr<const hw::sim::TextureSet> textures, int seed) {
    hw::sim::SimParams p = objectParams(settings, t);
    p.seed = seed;
    if (!nativeRate) p.frame_rate_hz = hw::sim::frameRateForSnapshots(p, hw::sim::kSnapshotsPerPath, settings.snapshot.interval_frames);
    auto rig = hw::sim::makeSimRig(p, textures);
    rig->arm().execute(rig->defaultMotion());
    return rig;
}

// The manual baseline's snapshot: every stereo feature of the frame the ground truth puts on the
// held object, as a person outlining the object in that image would keep.
Snapshot manualSnapshot(hw::Settings& settings, hw::sim::SimRig& rig, const Snapshot& auto_) {
    StereoFrame frame = rig.frameAt(auto_.time_s);
    StereoFeatureSet set = StereoFeatureExtractor(settings.sift, settings.stereo, rig.calibration()).process(frame.left, frame.right);
    Snapshot s;
    s.number = auto_.number, s.frame = auto_.frame, s.time_s = auto_.time_s, s.imageSize = frame.left.size();
    std::vector<int> keep;
    for (size_t i = 0; i < set.features.size(); ++i)
        if (eval::Scorer::classesAt(*rig.groundTruth(), *rig.surfaces(), {set.features[i].left.pt})[0] ==
            SurfaceClass::HeldObject)
            keep.push_back(int(i));
    s.descriptors.create(int(keep.size()), set.descriptors.cols, CV_32F);
    for (size_t k = 0; k < keep.size(); ++k) {
        SnapshotFeature f;
        f.feature = set.features[size_t(keep[k])];
        // No trajectories in a still image: each feature its own point (none shared between snapshots).
        f.trajectoryId = int64_t(auto_.number) * 100000 + int64_t(k);
        f.label = FeatureLabel::Object;
        s.features.push_back(f);
        set.descriptors.row(keep[k]).copyTo(s.descriptors.row(int(k)));
    }
    return s;
}

db::TestImage testScene(hw::Settings& settings, const std::vector<Taught>& objects, size_t target, int k,
                        double occlusion, bool nativeRate, std::shared_ptr<const hw::sim::TextureSet> textures) {
    std::mt19937 rng(unsigned(settings.sim.seed) * 7919u + unsigned(target) * 131u + unsigned(k));
    auto rig = rigFor(settings, objects[target], nativeRate, textures, settings.sim.seed * 1000 + int(target) * 9 + k + 17);
    double duration = rig->defaultMotion().waypoints_m.size() > 1
                          ? 4.0 * hw::sim::loadScene(rig->params()).pathSide / rig->params().arm_speed_mps
                          : 10.0;
    double t = std::uniform_real_distribution<double>(0.05 * duration, 0.95 * duration)(rng);
    rig->arm().advanceTo(t);
    Eigen::Vector3d g = rig->arm().truePosition();
    // Three unknown objects (clutter the database has never seen): one in front that covers part
    // of the target, two beside it.
    std::uniform_real_distribution<double> u(0, 1);
    auto side = [&] { return u(rng) < 0.5 ? -1.0 : 1.0; };
    std::vector<hw::sim::ClutterObject> clutter;
    // The box in front hides `occlusion` of the target's width in the image: placed in the left
    // camera's frame (x right, z forward) so that its near edge covers that much of the target.
    const auto& cam = rig->leftCamera();
    Eigen::Vector3d pt = cam.R_cw * g + cam.t_cw;
    double h = hw::sim::loadScene(rig->params()).cubeSize / 2;
    double zo = pt.z() - (0.09 + 0.04 * u(rng));
    double s = side(), edge = (pt.x() + s * h) / pt.z() - s * 2 * occlusion * h / pt.z();
    Eigen::Vector3d po(zo * edge + s * h, pt.y() + (-0.01 + 0.02 * u(rng)), zo);
    if (occlusion > 0) clutter.push_back({-1, cam.R_cw.transpose() * (po - cam.t_cw), 0.0});
    for (int c = 0; c < 2; ++c) {
        Eigen::Vector3d at = g + Eigen::Vector3d(side() * (0.10 + 0.06 * u(rng)), -0.02 + 0.10 * u(rng), -0.04 + 0.08 * u(rng));
        clutter.push_back({-1, at, -40 + 80 * u(rng)});
    }
    rig->addClutter(clutter);  // background to the labels
    std::map<uint16_t, int> objectOf;
    for (const auto& s : *rig->surfaces())
        if (s.cls == SurfaceClass::HeldObject) objectOf[s.id] = int(target);
    StereoFrame frame = rig->frameAt(t);
    db::TestImage img;
    img.name = objects[target].name + " scene " + std::to_string(k + 1);
    img.source = rig->description() + " at t = " + std::to_string(t) + " s";
    img.left = frame.left, img.right = frame.right;
    const auto& c = rig->calibration();
    img.calibration = rectifiedCalibrationJson(c.fx(), c.fy(), c.cxLeft(), c.cy(), c.baseline_m());
    img.labels = labelMask(*rig->groundTruth(), *rig->surfaces(), objectOf);
    img.classes = labelClasses(objects);
    img.labelledBy = "simulator ground truth";
    return img;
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

    hw::TeachingRequest armReq;
    armReq.kind = SessionKind::ArmTraining;
    armReq.maxSnapshots = snapshots, armReq.nativeRate = nativeRate, armReq.textures = textures;
    armReq.progressLabel = "fig8 arm training";
    hw::TeachingSession armSession(settings, armReq);
    hw::SessionOutcome armRun = runCliSession(armSession);
    ArmFeatures armFeatures = armFeaturesFrom(armRun.snapshots, armRun.source);
    auto arm = std::make_shared<const ArmDatabase>(armFeatures, settings.arm);

    std::vector<Taught> objects;
    for (int i = 0; i < n; ++i) {
        Taught t;
        t.shape = i % 2 == 0 ? "cube" : "can", t.index = i, t.name = t.shape + " " + std::to_string(i);
        hw::TeachingRequest req;
        req.kind = SessionKind::ObjectTeaching;
        req.sim = objectParams(settings, t);
        req.arm = arm, req.maxSnapshots = snapshots, req.nativeRate = nativeRate, req.textures = textures;
        req.progressLabel = "fig8 teach " + std::to_string(i + 1) + "/" + std::to_string(n);
        hw::TeachingSession session(settings, req);
        t.run = runCliSession(session);
        objects.push_back(std::move(t));
    }
    std::vector<TaughtObject> autoDb;
    for (const auto& t : objects) autoDb.push_back({t.name, t.run.snapshots});
    if (settings.refine.enabled && autoDb.size() > 1) refineAcrossObjects(autoDb, settings.refine);

    // The manual baseline: six of the teaching snapshots, evenly spread, segmented by the truth.
    std::vector<TaughtObject> manualDb;
    for (size_t o = 0; o < objects.size(); ++o) {
        auto rig = rigFor(settings, objects[o], nativeRate, textures, settings.sim.seed);
        TaughtObject m{objects[o].name, {}};
        size_t have = objects[o].run.snapshots.size();
        for (int k = 0; k < kManualSnapshots && have > 0; ++k) {
            size_t at = size_t(k) * have / kManualSnapshots;
            if (!m.snapshots.empty() && m.snapshots.back().number == objects[o].run.snapshots[at].number) continue;
            m.snapshots.push_back(manualSnapshot(settings, *rig, objects[o].run.snapshots[at]));
            progress("fig8 manual segmentation: object " + std::to_string(o + 1) + ", snapshot " + std::to_string(k + 1));
        }
        manualDb.push_back(std::move(m));
    }

    std::vector<db::TestImage> testImages;
    std::vector<TestFrame> frames;
    for (size_t o = 0; o < objects.size(); ++o)
        for (int k = 0; k < scenes; ++k) {
            if (interrupted()) throw Error("interrupted: fig8 was cancelled");
            testImages.push_back(testScene(settings, objects, o, k, occlusion, nativeRate, textures));
            frames.push_back(prepareTestFrame(testImages.back(), settings.sift, settings.stereo));
            progress("fig8 test scenes: " + std::to_string(frames.size()) + "/" + std::to_string(objects.size() * size_t(scenes)));
        }
    progressDone();

    nlohmann::json autoRows = nlohmann::json::array();
    int most = 0;
    for (const auto& t : autoDb) most = std::max(most, int(t.snapshots.size()));
    TestSetScore last;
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
    if (!outDir.empty()) {
        namespace fs = std::filesystem;
        std::string params = settings.json();
        db::ObjectDatabase a((fs::path(outDir) / "auto.heftdb").string(), db::ObjectDatabase::Access::ReadWrite);
        int64_t armSession = a.beginSession(db::SessionKind::ArmTraining, "", armRun.source, params);
        for (const auto& s : armRun.snapshots) a.addSnapshot(armSession, s);
        a.endSession(armSession, armRun.frames, armRun.frameRate_hz, false);
        for (size_t o = 0; o < autoDb.size(); ++o) {
            int64_t id = a.beginSession(db::SessionKind::ObjectTeaching, autoDb[o].name, objects[o].run.source, params);
            for (const auto& s : autoDb[o].snapshots) a.addSnapshot(id, s);
            a.endSession(id, objects[o].run.frames, objects[o].run.frameRate_hz, true);
        }
        db::ObjectDatabase m((fs::path(outDir) / "manual.heftdb").string(), db::ObjectDatabase::Access::ReadWrite);
        // The same arm database: both databases are recognised with the arm as a negative.
        int64_t manualArm = m.beginSession(db::SessionKind::ArmTraining, "", armRun.source, params);
        for (const auto& s : armRun.snapshots) m.addSnapshot(manualArm, s);
        m.endSession(manualArm, armRun.frames, armRun.frameRate_hz, false);
        for (const auto& t : manualDb) {
            int64_t id = m.beginSession(db::SessionKind::Manual, t.name, "ground-truth segmentation of teaching frames", params);
            for (const auto& s : t.snapshots) m.addSnapshot(id, s);
            m.endSession(id, 0, 0, true);
        }
        db::ObjectDatabase ts((fs::path(outDir) / "testset.heftdb").string(), db::ObjectDatabase::Access::ReadWrite);
        for (const auto& img : testImages) ts.addTestImage(img);
        a.addExperiment("fig8", params, jsonText(doc, -1));
        doc["databases"] = {{"auto", (fs::path(outDir) / "auto.heftdb").string()},
                            {"manual", (fs::path(outDir) / "manual.heftdb").string()},
                            {"testset", (fs::path(outDir) / "testset.heftdb").string()}};
    }
    writeJson(doc, jsonPath);
    std::printf("fig8: %d objects, %zu test images -> %s\n", n, frames.size(), jsonPath.c_str());
    return 0;
}

}  // namespace heft::app
