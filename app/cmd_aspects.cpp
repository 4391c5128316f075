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

namespace {

// The command's options, checked before anything is rendered.
struct AspectsOptions {
    int objects = 3;
    double yawStep_deg = 30;
    std::vector<double> pitches_deg, yaws_deg;
    std::vector<std::string> motions;
    std::vector<Grasp> grasps;  // of the motions that turn the object (the square: one)
    std::string views, json, outDir;
    std::vector<Grasp> graspsOf(const std::string& motion) const {
        return motion == "square" ? std::vector<Grasp>{{0.0, 0.0}} : grasps;
    }
};

AspectsOptions aspectsOptions(const Args& args, const hw::Settings& settings) {
    AspectsOptions o;
    o.objects = args.getInt("objects", 3);
    if (o.objects < 1) throw Error("--objects must be at least 1");
    o.yawStep_deg = args.getDouble("yaw-step", 30, 1, 360, "deg");
    o.pitches_deg = anglesFrom(args.get("pitches", "-60,-30,0,30,60"), "pitches");
    for (double p : o.pitches_deg)
        if (std::abs(p) > 75) throw Error("--pitches: " + std::to_string(p) + " deg is beyond the arm's tilt limit of 75 deg");
    for (double y = 0; y < 360 - 1e-9; y += o.yawStep_deg) o.yaws_deg.push_back(y);
    std::stringstream in(args.get("motions", "square,all-aspect"));
    for (std::string m; std::getline(in, m, ',');) {
        if (m != "square" && m != "turn" && m != "all-aspect") throw Error("--motions: unknown motion '" + m + "' (square, turn, all-aspect)");
        o.motions.push_back(m);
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
    o.grasps = graspsFrom(args.get("grasps", allSidesGraspList()), cube);
    // Test views: the object alone in clutter (free), or held by the gripper, the wrist turned (the
    // fingers then hide the middle of the faces they hold).
    o.views = args.get("views", "free");
    if (o.views != "free" && o.views != "held") throw Error("--views: '" + o.views + "' is neither free nor held");
    o.json = args.require("json");
    // --out DIR: the labelled views as a test set (`heft compare --testset`, the window's comparison)
    // and each motion's taught objects as a database.
    o.outDir = args.get("out", "");
    return o;
}

// Teaching runs at the camera's own rate (sim.frame_rate_hz, 15 Hz), not at the 4.5 Hz that
// gives the paper's 18 snapshots per square: a turning face changes 3.3 times less between
// frames, so its trajectories live long enough to be snapshotted (one cube's level views: 0.72
// detected against 0.36 at 4.5 Hz). Both motions are taught at the same rate.
constexpr bool kNativeRate = true;

// The progress bar's steps: the views, then per motion the arm training and each grasp taught.
struct Steps {
    int done = 0, total = 0;
    void next() { progressStep(++done, total); }
};

// The views first: the same scenes score every motion's database.
void renderViews(const AspectsOptions& o, const hw::Settings& settings, const std::vector<hw::sim::Fig8Object>& objects,
                 const std::shared_ptr<const hw::sim::TextureSet>& textures, db::ObjectDatabase* testSet, Steps& steps,
                 std::vector<View>& views, std::vector<TestFrame>& frames) {
    for (size_t k = 0; k < objects.size(); ++k)
        for (double pitch : o.pitches_deg)
            for (double yaw : o.yaws_deg) {
                if (interrupted()) throw Error("interrupted: aspects was cancelled");
                View v{k, yaw, pitch, Eigen::Isometry3d::Identity()};
                db::TestImage img =
                    hw::sim::aspectTestScene(settings, objects, k, yaw, pitch, o.views == "held", textures, v.cameraFromObject);
                frames.push_back(prepareTestFrame(img, settings.sift, settings.stereo));
                if (testSet) testSet->addTestImage(img);
                views.push_back(std::move(v));
                steps.next();
                progress("aspects views: " + std::to_string(views.size()) + "/" +
                         std::to_string(objects.size() * o.yaws_deg.size() * o.pitches_deg.size()));
            }
}

// One motion's arm training and objects, each in its grasps, refined; its database with --out.
struct TaughtMotion {
    std::vector<TaughtObject> objects;
    ArmFeatures arm;
};
TaughtMotion teachMotion(const AspectsOptions& o, const std::string& motion, const hw::Settings& s,
                         const std::vector<hw::sim::Fig8Object>& objects, const std::shared_ptr<const hw::sim::TextureSet>& textures,
                         Steps& steps) {
    std::vector<hw::BatchObject> list;
    std::vector<hw::sim::GraspAngles> grasps;
    const std::vector<Grasp> named = o.graspsOf(motion);
    for (const Grasp& grasp : named) grasps.push_back({grasp.yaw, grasp.pitch});
    for (const auto& object : objects) list.push_back({object.name, hw::sim::fig8ObjectParams(s, object), grasps});
    hw::BatchTeaching batch;
    batch.textures = textures, batch.nativeRate = kNativeRate;
    batch.armLabel = "aspects " + motion + " arm training";
    batch.label = [&](size_t k, size_t g) {
        return "aspects " + motion + " teach " + std::to_string(k + 1) + "/" + std::to_string(o.objects) +
               (named.size() > 1 ? ", grasp " + named[g].text() : "");
    };
    hw::BatchHooks hooks;
    hooks.run = [](hw::TeachingSession& session) { return runCliSession(session); };
    hooks.before = [&](int) { steps.next(); };
    hw::TaughtBatch run = hw::teachAll(s, batch, list, hooks);
    TaughtMotion out{{}, run.armFeatures};
    std::vector<std::vector<GraspRun>> runs(objects.size());
    for (size_t k = 0; k < objects.size(); ++k) {
        TaughtObject t{objects[k].name, {}};
        for (hw::SessionOutcome& grasp : run.objects[k]) {
            runs[k].push_back({grasp.source, grasp.frames, grasp.frameRate_hz});
            if (!t.snapshots.empty()) t.graspStarts.push_back(t.snapshots.size());
            t.snapshots.insert(t.snapshots.end(), std::make_move_iterator(grasp.snapshots.begin()),
                               std::make_move_iterator(grasp.snapshots.end()));
        }
        out.objects.push_back(std::move(t));
    }
    if (s.refine.enabled && out.objects.size() > 1) refineAcrossObjects(out.objects, s.refine);
    if (!o.outDir.empty()) writeMotionDatabase(motionDatabase(o.outDir, motion), s, run.arm, out.objects, runs);
    return out;
}

// What one motion's views add up to per object.
struct ObjectTally {
    std::vector<double> errorsMm, errorsDeg;
    std::optional<double> worstYaw;          // the least detected fraction over the yaws at pitch 0
    std::optional<double> worstConfirmable;  // ... over the level views that show at least recog.min_matches features
    int unconfirmable = 0;
    std::map<double, std::pair<int, int>> atYaw;  // every pitch together: the object's features shown and recognised
};

// Where the false matches come from: a detection's inliers, beside a detection of the object they
// name (top-down matches, or on the object as its pose places it), or the ratio test's alone for
// an object no detection placed in the view.
void addFalseMatchSources(nlohmann::json& row, const Recognition& rec, const TestFrame& frame) {
    std::set<int> detectedObjects;
    for (const Detection& d : rec.detections) detectedObjects.insert(d.objectIndex);
    int inliers = 0, beside = 0, alone = 0;
    for (size_t i = 0; i < frame.truthObject.size(); ++i) {
        if (!frame.truthObject[i].empty() || rec.recognizedObject[i] < 0) continue;
        if (rec.confirmedObject[i] >= 0) ++inliers;
        else if (detectedObjects.count(rec.recognizedObject[i])) ++beside;
        else ++alone;
    }
    row["false_inliers"] = inliers, row["false_beside_detection"] = beside, row["false_without_detection"] = alone;
}

// One view's row, its figures added to its object's tally.
nlohmann::json viewRow(const std::string& motion, const View& v, const std::string& name, const FrameScore& score,
                       const TestFrame& frame, int minMatches, ObjectTally& tally) {
    // A view that shows none of the object's features (a bare face turned to the camera) has no
    // fraction to score: null, and left out of the least over yaw.
    const bool scored = score.objectFeatures > 0;
    const double detected = scored ? double(score.recognisedRight) / score.objectFeatures : 0.0;
    nlohmann::json row = {{"motion", motion}, {"object", name}, {"yaw_deg", v.yaw},
                          {"pitch_deg", v.pitch}, {"detected", scored ? nlohmann::json(detected) : nlohmann::json(nullptr)},
                          {"false", score.backgroundFeatures ? double(score.falseMatches) / score.backgroundFeatures : 0.0},
                          {"object_features", score.objectFeatures}, {"false_matches", score.falseMatches},
                          {"pose_error_mm", nullptr}, {"pose_error_deg", nullptr}};
    addFalseMatchSources(row, score.recognition, frame);
    for (const Detection& d : score.recognition.detections) {
        if (d.object != name || !d.pose) continue;
        // The model's frame is the gripper's: the detection's pose is the object's.
        Eigen::Isometry3d error = v.cameraFromObject.inverse() * *d.pose;
        double mm = error.translation().norm() * 1000, deg = Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI;
        row["pose_error_mm"] = mm, row["pose_error_deg"] = deg, row["inliers"] = d.inliers;
        tally.errorsMm.push_back(mm), tally.errorsDeg.push_back(deg);
        break;
    }
    if (scored) {
        auto& [shown, recognised] = tally.atYaw[v.yaw];
        shown += score.objectFeatures, recognised += score.recognisedRight;
    }
    if (v.pitch == 0 && scored) {
        tally.worstYaw = std::min(tally.worstYaw.value_or(detected), detected);
        if (score.objectFeatures >= minMatches) tally.worstConfirmable = std::min(tally.worstConfirmable.value_or(detected), detected);
        else ++tally.unconfirmable;
    }
    return row;
}

nlohmann::json orNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// One object's summary line of a motion (and its line on stdout).
nlohmann::json objectSummary(const std::string& motion, const std::string& name, const TaughtObject& taught, const ObjectTally& t,
                             int minMatches) {
    std::optional<double> worstPooled;  // the least over yaws of the fraction over all pitches
    for (const auto& [yaw, counts] : t.atYaw) worstPooled = std::min(worstPooled.value_or(1.0), double(counts.second) / counts.first);
    auto medianOrNull = [](const std::vector<double>& v) { return v.empty() ? nlohmann::json(nullptr) : nlohmann::json(median(v)); };
    nlohmann::json line = {{"motion", motion}, {"object", name}, {"min_detected_over_yaw", orNull(worstPooled)},
                           {"snapshots", taught.snapshots.size()}, {"grasps", taught.graspStarts.size() + 1},
                           {"min_detected_over_yaw_at_pitch_0", orNull(t.worstYaw)},
                           {"min_detected_over_yaw_at_pitch_0_confirmable", orNull(t.worstConfirmable)},
                           {"level_views_too_few_features", t.unconfirmable},
                           {"median_pose_error_mm", medianOrNull(t.errorsMm)},
                           {"median_pose_error_deg", medianOrNull(t.errorsDeg)},
                           {"posed_views", t.errorsMm.size()}};
    std::printf("  %-10s %-8s %3zu snapshots: least detected over yaw %.3f (every pitch together), at pitch 0 %.3f (%.3f over the views with %d features or more), median pose error %.1f mm %.1f deg (%zu views with a pose)\n",
                motion.c_str(), name.c_str(), taught.snapshots.size(), worstPooled.value_or(NAN), t.worstYaw.value_or(NAN),
                t.worstConfirmable.value_or(NAN), minMatches, median(t.errorsMm), median(t.errorsDeg), t.errorsMm.size());
    return line;
}

// One motion's model recognised in every view: the rows, and the summary per object and in all.
void scoreMotion(const std::string& motion, const TaughtMotion& taught, const hw::Settings& s, const std::vector<hw::sim::Fig8Object>& objects,
                 const std::vector<View>& views, const std::vector<TestFrame>& frames, nlohmann::json& rows, nlohmann::json& summary) {
    Recognizer recognizer(featureSetOf(taught.objects, 0, taught.arm.descriptors), s.recog);
    // Each view recognised once: the set's figures and each view's, with its detections.
    std::vector<FrameScore> perView;
    TestSetScore all = scoreTestSet(recognizer, frames, &perView);
    std::map<size_t, ObjectTally> tallies;
    double worstFalse = 0;  // the highest false fraction of one view
    for (size_t k = 0; k < views.size(); ++k) {
        const View& v = views[k];
        nlohmann::json row = viewRow(motion, v, objects[v.object].name, perView[k], frames[k], s.recog.min_matches, tallies[v.object]);
        worstFalse = std::max(worstFalse, row["false"].get<double>());
        rows.push_back(row);
    }
    for (size_t k = 0; k < objects.size(); ++k)
        summary.push_back(objectSummary(motion, objects[k].name, taught.objects[k], tallies[k], s.recog.min_matches));
    std::printf("  %-10s all views: detected %.3f, false %.4f (%.4f in the view with most)\n", motion.c_str(), all.detected.mean,
                all.falseRate, worstFalse);
    summary.push_back({{"motion", motion}, {"object", "all"}, {"detected", all.detected.mean}, {"false", all.falseRate},
                       {"max_false_per_view", worstFalse}});
}

// --out DIR: nothing there may be overwritten; the test set opened.
std::optional<db::ObjectDatabase> openTestSet(const AspectsOptions& o) {
    if (o.outDir.empty()) return std::nullopt;
    std::filesystem::create_directories(o.outDir);
    auto path = std::filesystem::path(o.outDir) / "aspects-testset.heftdb";
    if (std::filesystem::exists(path)) throw Error(path.string() + " exists: aspects writes a fresh test set");
    for (const auto& m : o.motions)
        if (std::filesystem::exists(motionDatabase(o.outDir, m))) throw Error(motionDatabase(o.outDir, m) + " exists: aspects writes fresh databases");
    return std::make_optional<db::ObjectDatabase>(path.string(), db::ObjectDatabase::Access::ReadWrite);
}

}  // namespace

int runAspects(const Args& args, hw::Settings& settings) {
    const AspectsOptions o = aspectsOptions(args, settings);
    // The turning motions take a snapshot every snapshot.turn_interval_frames (3), not the
    // paper's 5, by the product's own snapshot rule: the square never turns and keeps the 5 (and
    // Tables 1-3 and Figure 8 with it). --turn-interval-frames is the same parameter.
    const int turnInterval = settings.snapshot.turn_interval_frames;  // --turn-interval-frames: applySettings
    std::optional<db::ObjectDatabase> testSet = openTestSet(o);
    installInterruptHandler();
    auto textures = hw::sim::loadTextures(settings.sim, hw::sim::loadScene(settings.sim));
    std::vector<hw::sim::Fig8Object> objects;
    for (int i = 0; i < o.objects; ++i) objects.push_back({"cube " + std::to_string(i), "cube", i});
    Steps steps;
    steps.total = o.objects * int(o.yaws_deg.size() * o.pitches_deg.size());
    for (const auto& m : o.motions) steps.total += 1 + o.objects * int(o.graspsOf(m).size());

    std::vector<View> views;
    std::vector<TestFrame> frames;  // one per view
    renderViews(o, settings, objects, textures, testSet ? &*testSet : nullptr, steps, views, frames);
    nlohmann::json rows = nlohmann::json::array(), summary = nlohmann::json::array();
    const std::string givenMotion = settings.sim.motion;
    for (const std::string& motion : o.motions) {
        settings.sim.motion = motion;  // the arm training and every object of this motion
        TaughtMotion taught = teachMotion(o, motion, settings, objects, textures, steps);
        scoreMotion(motion, taught, settings, objects, views, frames, rows, summary);
    }
    progressDone();
    settings.sim.motion = givenMotion;
    nlohmann::json graspsJson = nlohmann::json::array();
    for (const Grasp& g : o.grasps) graspsJson.push_back({{"yaw_deg", g.yaw}, {"pitch_deg", g.pitch}});
    nlohmann::json doc = {{"experiment", "aspects"}, {"objects", o.objects}, {"yaw_step_deg", o.yawStep_deg}, {"pitches_deg", o.pitches_deg},
                          {"grasps", graspsJson}, {"views", o.views}, {"seed", settings.sim.seed}, {"stereo_mode", settings.stereo.mode},
                          {"native_rate", kNativeRate}, {"turn_interval_frames", turnInterval},
                          {"textures", settings.sim.textures.empty() ? "procedural" : settings.sim.textures},
                          {"rows", rows}, {"summary", summary},
                          {"criteria", {{"min_detected_every_yaw", 0.6}, {"max_false", 0.01}, {"median_pose_error_mm", 10}, {"median_pose_error_deg", 5}}}};
    if (!o.outDir.empty()) {
        doc["testset"] = (std::filesystem::path(o.outDir) / "aspects-testset.heftdb").string();
        for (const auto& m : o.motions) doc["databases"][m] = motionDatabase(o.outDir, m);
    }
    writeJson(doc, o.json);
    std::printf("aspects: %d objects x %zu views, motions %zu -> %s\n", o.objects, o.yaws_deg.size() * o.pitches_deg.size(),
                o.motions.size(), o.json.c_str());
    return 0;
}

}  // namespace heft::app
