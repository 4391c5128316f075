// heft experiment aspects (issue 22): how much of each object Heft recognises from every side.
// Every object (cubes: six faces, each its own image) is taught twice, with the paper's square and
// with the all-aspect motion, each with an arm database trained on the same motion; then each is
// recognised in cluttered views with the wrist turned to every yaw and tilted to every pitch,
// scored by the simulator's labels (the detected fraction of the object's features, false
// matches) and the pose against the simulator's truth.
#include "app/experiment_aspects.h"

#include "app/cli_session.h"
#include "hw/session/batch_teaching.h"
#include "app/grasps.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/comparison.h"
#include "core/recog/test_set.h"
#include "hw/sim/fig8_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

namespace heft::app {

namespace {


double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct View {
    size_t object;
    double yaw, pitch;
    Eigen::Isometry3d cameraFromObject;  // the simulator's truth
};


struct GraspRun {
    std::string source;
    int64_t frames = 0;
    double frameRate_hz = 0;
};

std::string motionDatabase(const std::string& outDir, const std::string& motion) {
    return (std::filesystem::path(outDir) / ("aspects-" + motion + ".heftdb")).string();
}

// --out DIR: a motion's taught objects as a database (`heft compare`, the window): its arm
// training, then one teaching session per object and grasp (each session one grasp, as `heft
// teach --resume` adds them), the snapshots as refined.
void writeMotionDatabase(const std::string& path, const hw::Settings& settings, const hw::SessionOutcome& armRun,
                         const std::vector<TaughtObject>& taught, const std::vector<std::vector<GraspRun>>& runs) {
    db::ObjectDatabase d(path, db::ObjectDatabase::Access::ReadWrite);
    const std::string params = settings.json();
    d.storeSession({SessionKind::ArmTraining, "", armRun.source, params, armRun.frames, armRun.frameRate_hz}, armRun.snapshots,
                   db::ObjectDatabase::OtherSessions::Keep);
    for (size_t o = 0; o < taught.size(); ++o) {
        const TaughtObject& t = taught[o];
        for (size_t g = 0; g < runs[o].size(); ++g) {
            const size_t from = g == 0 ? 0 : t.graspStarts[g - 1];
            const size_t to = g < t.graspStarts.size() ? t.graspStarts[g] : t.snapshots.size();
            const std::vector<Snapshot> grasp(t.snapshots.begin() + long(from), t.snapshots.begin() + long(to));
            d.storeSession({SessionKind::ObjectTeaching, t.name, runs[o][g].source, params, runs[o][g].frames, runs[o][g].frameRate_hz}, grasp,
                         g == 0 ? db::ObjectDatabase::OtherSessions::Replace : db::ObjectDatabase::OtherSessions::Keep);
        }
    }
}

}  // namespace

int runAspects(const Args& args, hw::Settings& settings) {
    int n = args.getInt("objects", 3);
    if (n < 1) throw Error("--objects must be at least 1");
    double yawStep = args.getDouble("yaw-step", 30, 1, 360, "deg");
    std::vector<double> pitches = anglesFrom(args.get("pitches", "-60,-30,0,30,60"), "pitches");
    for (double p : pitches)
        if (std::abs(p) > 75) throw Error("--pitches: " + std::to_string(p) + " deg is beyond the arm's tilt limit of 75 deg");
    std::vector<std::string> motions;
    {
        std::stringstream in(args.get("motions", "square,all-aspect"));
        for (std::string m; std::getline(in, m, ',');) {
            if (m != "square" && m != "turn" && m != "all-aspect")
                throw Error("--motions: unknown motion '" + m + "' (square, turn, all-aspect)");
            motions.push_back(m);
        }
    }
    // The motions that turn the object are taught once per grasp (the object set down and gripped
    // again, turned about the vertical by YAW, first tipped on its side by PITCH: "YAW" or
    // "YAW/PITCH"): the faces the fingers hold in one grasp are seen whole in the next. Four
    // quarter turns and the cube tipped on its side by default (hw::sim::kAllSidesGrasps): whatever
    // the grasp, the wrist yaws that bring a held face to the camera show it in narrow strips beside
    // a finger, and a face turned 30-60 degrees from the camera is learned well only in the grasps
    // that show it at another wrist yaw (level views 0.83 with 0 and 90, 0.94 with all four); the
    // palm hides the top, which the tipped grasp shows as a side face (pitch +60 views 0.10-0.65 in
    // the mean of the cubes without it, 0.80-1.00 with it). The square is the paper's: one grasp.
    hw::sim::SimParams cube = settings.sim;  // the rig's own rule for a grasp, checked before anything is rendered
    cube.object = "cube";
    const std::vector<Grasp> grasps = graspsFrom(args.get("grasps", allSidesGraspList()), cube);
    // Test views: the object alone in clutter (free), or held by the gripper, the wrist turned (the
    // fingers then hide the middle of the faces they hold).
    const std::string viewsKind = args.get("views", "free");
    if (viewsKind != "free" && viewsKind != "held") throw Error("--views: '" + viewsKind + "' is neither free nor held");
    // Teaching runs at the camera's own rate (sim.frame_rate_hz, 15 Hz), not at the 4.5 Hz that
    // gives the paper's 18 snapshots per square: a turning face changes 3.3 times less between
    // frames, so its trajectories live long enough to be snapshotted (one cube's level views:
    // 0.72 detected against 0.36 at 4.5 Hz). Both motions are taught at the same rate.
    const bool nativeRate = true;
    // The turning motions take a snapshot every snapshot.turn_interval_frames (3), not the
    // paper's 5, by the product's own snapshot rule: the square never turns and keeps the 5 (and
    // Tables 1-3 and Figure 8 with it). --turn-interval-frames is the same parameter.
    const int turnInterval = settings.snapshot.turn_interval_frames;  // --turn-interval-frames: applySettings
    std::string jsonPath = args.require("json");
    // --out DIR: the labelled views as a test set (`heft compare --testset`, the window's comparison)
    // and each motion's taught objects as a database.
    std::string outDir = args.get("out", "");
    std::optional<db::ObjectDatabase> testSet;
    if (!outDir.empty()) {
        std::filesystem::create_directories(outDir);
        auto path = std::filesystem::path(outDir) / "aspects-testset.heftdb";
        if (std::filesystem::exists(path)) throw Error(path.string() + " exists: aspects writes a fresh test set");
        for (const auto& m : motions)
            if (std::filesystem::exists(motionDatabase(outDir, m)))
                throw Error(motionDatabase(outDir, m) + " exists: aspects writes fresh databases");
        testSet.emplace(path.string(), db::ObjectDatabase::Access::ReadWrite);
    }
    installInterruptHandler();
    auto textures = hw::sim::loadTextures(settings.sim, hw::sim::loadScene(settings.sim));
    std::vector<hw::sim::Fig8Object> objects;
    for (int i = 0; i < n; ++i) objects.push_back({"cube " + std::to_string(i), "cube", i});

    std::vector<double> yaws;
    for (double y = 0; y < 360 - 1e-9; y += yawStep) yaws.push_back(y);
    auto graspsOf = [&](const std::string& motion) { return motion == "square" ? std::vector<Grasp>{{0.0, 0.0}} : grasps; };
    int steps = n * int(yaws.size() * pitches.size());
    for (const auto& m : motions) steps += 1 + n * int(graspsOf(m).size());
    int step = 0;

    // The views first: the same scenes score every motion's database.
    std::vector<View> views;
    std::vector<TestFrame> frames;  // one per view
    for (size_t o = 0; o < objects.size(); ++o)
        for (double pitch : pitches)
            for (double yaw : yaws) {
                if (interrupted()) throw Error("interrupted: aspects was cancelled");
                View v{o, yaw, pitch, Eigen::Isometry3d::Identity()};
                db::TestImage img = hw::sim::aspectTestScene(settings, objects, o, yaw, pitch, viewsKind == "held", textures,
                                                                  v.cameraFromObject);
                frames.push_back(prepareTestFrame(img, settings.sift, settings.stereo));
                if (testSet) testSet->addTestImage(img);
                views.push_back(std::move(v));
                progressStep(++step, steps);
                progress("aspects views: " + std::to_string(views.size()) + "/" +
                         std::to_string(objects.size() * yaws.size() * pitches.size()));
            }

    nlohmann::json rows = nlohmann::json::array(), summary = nlohmann::json::array();
    const std::string givenMotion = settings.sim.motion;
    for (const std::string& motion : motions) {
        hw::Settings& s = settings;
        s.sim.motion = motion;  // the arm training and every object of this motion
        std::vector<hw::BatchObject> list;
        std::vector<hw::sim::GraspAngles> grasps;
        for (const Grasp& grasp : graspsOf(motion)) grasps.push_back({grasp.yaw, grasp.pitch});
        for (const auto& object : objects) list.push_back({object.name, hw::sim::fig8ObjectParams(s, object), grasps});
        hw::BatchTeaching batch;
        batch.textures = textures, batch.nativeRate = nativeRate;
        batch.armLabel = "aspects " + motion + " arm training";
        batch.label = [&](size_t o, size_t g) {
            const std::vector<Grasp> named = graspsOf(motion);
            return "aspects " + motion + " teach " + std::to_string(o + 1) + "/" + std::to_string(n) +
                   (named.size() > 1 ? ", grasp " + named[g].text() : "");
        };
        hw::BatchHooks hooks;
        hooks.run = [](hw::TeachingSession& session) { return runCliSession(session); };
        hooks.before = [&](int) { progressStep(++step, steps); };
        hw::TaughtBatch batchRun = hw::teachAll(s, batch, list, hooks);
        const hw::SessionOutcome& armRun = batchRun.arm;
        const ArmFeatures& armFeatures = batchRun.armFeatures;
        std::vector<TaughtObject> taught;
        std::vector<std::vector<GraspRun>> runs(objects.size());
        for (size_t o = 0; o < objects.size(); ++o) {
            TaughtObject t{objects[o].name, {}};
            for (hw::SessionOutcome& run : batchRun.objects[o]) {
                runs[o].push_back({run.source, run.frames, run.frameRate_hz});
                if (!t.snapshots.empty()) t.graspStarts.push_back(t.snapshots.size());
                t.snapshots.insert(t.snapshots.end(), std::make_move_iterator(run.snapshots.begin()),
                                   std::make_move_iterator(run.snapshots.end()));
            }
            taught.push_back(std::move(t));
        }
        if (s.refine.enabled && taught.size() > 1) refineAcrossObjects(taught, s.refine);
        if (!outDir.empty()) writeMotionDatabase(motionDatabase(outDir, motion), s, armRun, taught, runs);
        Recognizer recognizer(featureSetOf(taught, 0, armFeatures.descriptors), s.recog);
        std::map<size_t, std::vector<double>> errorsMm, errorsDeg;
        std::map<size_t, double> worstYaw;  // per object: the least detected fraction over the yaws at pitch 0
        // Per object and yaw, every pitch together: the object's features shown and recognised.
        std::map<std::pair<size_t, double>, std::pair<int, int>> atYaw;
        double worstFalse = 0;  // the highest false fraction of one view
        // ... over the level views that show at least the matches any detection needs
        // (recog.min_matches): below that no model can be recognised, whatever it learned.
        std::map<size_t, double> worstConfirmable;
        std::map<size_t, int> unconfirmable;
        // Each view recognised once: the set's figures and each view's, with its detections.
        std::vector<FrameScore> perView;
        TestSetScore all = scoreTestSet(recognizer, frames, &perView);
        for (size_t k = 0; k < views.size(); ++k) {
            const View& v = views[k];
            const FrameScore& score = perView[k];
            // A view that shows none of the object's features (a bare face turned to the camera)
            // has no fraction to score: null, and left out of the least over yaw.
            const bool scored = score.objectFeatures > 0;
            const double detected = scored ? double(score.recognisedRight) / score.objectFeatures : 0.0;
            nlohmann::json row = {{"motion", motion}, {"object", objects[v.object].name}, {"yaw_deg", v.yaw},
                                  {"pitch_deg", v.pitch}, {"detected", scored ? nlohmann::json(detected) : nlohmann::json(nullptr)},
                                  {"false", score.backgroundFeatures ? double(score.falseMatches) / score.backgroundFeatures : 0.0},
                                  {"object_features", score.objectFeatures}, {"false_matches", score.falseMatches},
                                  {"pose_error_mm", nullptr}, {"pose_error_deg", nullptr}};
            {  // Where the false matches come from: a detection's inliers, beside a detection of the
               // object they name (top-down matches, or on the object as its pose places it), or
               // the ratio test's alone for an object no detection placed in the view.
                const Recognition& rec = score.recognition;
                std::set<int> detectedObjects;
                for (const Detection& d : rec.detections) detectedObjects.insert(d.objectIndex);
                int inliers = 0, beside = 0, alone = 0;
                for (size_t i = 0; i < frames[k].truthObject.size(); ++i) {
                    if (!frames[k].truthObject[i].empty() || rec.recognizedObject[i] < 0) continue;
                    if (rec.confirmedObject[i] >= 0) ++inliers;
                    else if (detectedObjects.count(rec.recognizedObject[i])) ++beside;
                    else ++alone;
                }
                row["false_inliers"] = inliers, row["false_beside_detection"] = beside, row["false_without_detection"] = alone;
            }
            for (const Detection& d : score.recognition.detections) {
                if (d.object != objects[v.object].name || !d.pose) continue;
                // The model's frame is the gripper's: the detection's pose is the object's.
                Eigen::Isometry3d error = v.cameraFromObject.inverse() * *d.pose;
                double mm = error.translation().norm() * 1000, deg = Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI;
                row["pose_error_mm"] = mm, row["pose_error_deg"] = deg, row["inliers"] = d.inliers;
                errorsMm[v.object].push_back(mm), errorsDeg[v.object].push_back(deg);
                break;
            }
            if (scored) {
                auto& [shown, recognised] = atYaw[{v.object, v.yaw}];
                shown += score.objectFeatures, recognised += score.recognisedRight;
            }
            worstFalse = std::max(worstFalse, row["false"].get<double>());
            if (v.pitch == 0 && scored) {
                auto [it, added] = worstYaw.emplace(v.object, detected);
                if (!added) it->second = std::min(it->second, detected);
                if (score.objectFeatures >= s.recog.min_matches) {
                    auto [c, first] = worstConfirmable.emplace(v.object, detected);
                    if (!first) c->second = std::min(c->second, detected);
                } else {
                    ++unconfirmable[v.object];
                }
            }
            rows.push_back(row);
        }
        for (size_t o = 0; o < objects.size(); ++o) {
            std::optional<double> worstPooled;  // the least over yaws of the fraction over all pitches
            for (const auto& [key, counts] : atYaw)
                if (key.first == o) worstPooled = std::min(worstPooled.value_or(1.0), double(counts.second) / counts.first);
            nlohmann::json line = {{"motion", motion}, {"object", objects[o].name},
                                   {"min_detected_over_yaw", worstPooled ? nlohmann::json(*worstPooled) : nlohmann::json(nullptr)},
                                   {"snapshots", taught[o].snapshots.size()}, {"grasps", taught[o].graspStarts.size() + 1},
                                   {"min_detected_over_yaw_at_pitch_0", worstYaw.count(o) ? nlohmann::json(worstYaw[o]) : nlohmann::json(nullptr)},
                                   {"min_detected_over_yaw_at_pitch_0_confirmable",
                                    worstConfirmable.count(o) ? nlohmann::json(worstConfirmable[o]) : nlohmann::json(nullptr)},
                                   {"level_views_too_few_features", unconfirmable[o]},
                                   {"median_pose_error_mm", errorsMm[o].empty() ? nlohmann::json(nullptr) : nlohmann::json(median(errorsMm[o]))},
                                   {"median_pose_error_deg", errorsDeg[o].empty() ? nlohmann::json(nullptr) : nlohmann::json(median(errorsDeg[o]))},
                                   {"posed_views", errorsMm[o].size()}};
            summary.push_back(line);
            std::printf("  %-10s %-8s %3zu snapshots: least detected over yaw %.3f (every pitch together), at pitch 0 %.3f (%.3f over the views with %d features or more), median pose error %.1f mm %.1f deg (%zu views with a pose)\n",
                        motion.c_str(), objects[o].name.c_str(), taught[o].snapshots.size(), worstPooled.value_or(NAN),
                        worstYaw.count(o) ? worstYaw[o] : NAN, worstConfirmable.count(o) ? worstConfirmable[o] : NAN,
                        s.recog.min_matches, median(errorsMm[o]), median(errorsDeg[o]), errorsMm[o].size());
        }
        std::printf("  %-10s all views: detected %.3f, false %.4f (%.4f in the view with most)\n", motion.c_str(), all.detected.mean,
                    all.falseRate, worstFalse);
        summary.push_back({{"motion", motion}, {"object", "all"}, {"detected", all.detected.mean}, {"false", all.falseRate},
                           {"max_false_per_view", worstFalse}});
    }
    progressDone();
    settings.sim.motion = givenMotion;
    nlohmann::json graspsJson = nlohmann::json::array();
    for (const Grasp& g : grasps) graspsJson.push_back({{"yaw_deg", g.yaw}, {"pitch_deg", g.pitch}});
    nlohmann::json doc = {{"experiment", "aspects"}, {"objects", n}, {"yaw_step_deg", yawStep}, {"pitches_deg", pitches},
                          {"grasps", graspsJson}, {"views", viewsKind}, {"seed", settings.sim.seed}, {"stereo_mode", settings.stereo.mode}, {"native_rate", nativeRate}, {"turn_interval_frames", turnInterval},
                          {"textures", settings.sim.textures.empty() ? "procedural" : settings.sim.textures},
                          {"rows", rows}, {"summary", summary},
                          {"criteria", {{"min_detected_every_yaw", 0.6}, {"max_false", 0.01}, {"median_pose_error_mm", 10}, {"median_pose_error_deg", 5}}}};
    if (!outDir.empty()) {
        doc["testset"] = (std::filesystem::path(outDir) / "aspects-testset.heftdb").string();
        for (const auto& m : motions) doc["databases"][m] = motionDatabase(outDir, m);
    }
    writeJson(doc, jsonPath);
    std::printf("aspects: %d objects x %zu views, motions %zu -> %s\n", n, yaws.size() * pitches.size(), motions.size(), jsonPath.c_str());
    return 0;
}

}  // namespace heft::app
