#include "hw/experiments/aspects_experiment.h"

#include "core/db/object_database.h"
#include "core/eval/statistics.h"
#include "core/recog/test_set.h"
#include "hw/session/batch_teaching.h"
#include "hw/sim/fig8_scenes.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace heft::hw::experiments {

namespace {

namespace fs = std::filesystem;

// Teaching runs at the camera's own rate (sim.frame_rate_hz, 15 Hz), not at the 4.5 Hz that
// gives the paper's 18 snapshots per square: a turning face changes 3.3 times less between
// frames, so its trajectories live long enough to be snapshotted (one cube's level views: 0.72
// detected against 0.36 at 4.5 Hz). Both motions are taught at the same rate.
constexpr bool kNativeRate = true;

std::optional<double> medianOf(const std::vector<double>& v) { return v.empty() ? std::nullopt : std::optional(eval::median(v)); }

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
    return (fs::path(outDir) / ("aspects-" + motion + ".heftdb")).string();
}
std::string testSetPath(const std::string& outDir) { return (fs::path(outDir) / "aspects-testset.heftdb").string(); }

// --out DIR: a motion's taught objects as a database (`heft compare`, the window): its arm
// training, then one teaching session per object and grasp (each session one grasp, as `heft
// teach --resume` adds them), the snapshots as refined.
void writeMotionDatabase(const std::string& path, const Settings& settings, const SessionOutcome& armRun,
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

// The views first: the same scenes score every motion's database.
void renderViews(const AspectsOptions& o, const Settings& settings, const std::vector<sim::Fig8Object>& objects,
                 const std::shared_ptr<const sim::TextureSet>& textures, db::ObjectDatabase* testSet, ExperimentProgress& progress,
                 std::vector<View>& views, std::vector<TestFrame>& frames) {
    const std::vector<double> yaws = o.yaws_deg();
    for (size_t k = 0; k < objects.size(); ++k)
        for (double pitch : o.pitches_deg)
            for (double yaw : yaws) {
                progress.stopIfAsked();
                View v{k, yaw, pitch, Eigen::Isometry3d::Identity()};
                db::TestImage img = sim::aspectTestScene(settings, objects, k, yaw, pitch, o.views == "held", textures, v.cameraFromObject);
                frames.push_back(prepareTestFrame(img, settings.sift, settings.stereo));
                if (testSet) testSet->addTestImage(img);
                views.push_back(std::move(v));
                progress.next();
                progress.line("aspects views: " + std::to_string(views.size()) + "/" +
                              std::to_string(objects.size() * yaws.size() * o.pitches_deg.size()));
            }
}

// One motion's arm training and objects, each in its grasps, refined; its database with --out.
struct TaughtMotion {
    std::vector<TaughtObject> objects;
    ArmFeatures arm;
};
TaughtMotion teachMotion(const AspectsOptions& o, const std::string& motion, const Settings& s,
                         const std::vector<sim::Fig8Object>& objects, const std::shared_ptr<const sim::TextureSet>& textures,
                         ExperimentProgress& progress) {
    std::vector<BatchObject> list;
    const std::vector<sim::GraspAngles> grasps = o.graspsOf(motion);
    for (const auto& object : objects) list.push_back({object.name, sim::fig8ObjectParams(s, object), grasps});
    BatchTeaching batch;
    batch.textures = textures, batch.nativeRate = kNativeRate;
    batch.armLabel = "aspects " + motion + " arm training";
    batch.label = [&](size_t k, size_t g) {
        return "aspects " + motion + " teach " + std::to_string(k + 1) + "/" + std::to_string(o.objects) +
               (grasps.size() > 1 ? ", grasp " + sim::graspText(grasps[g]) : "");
    };
    BatchHooks hooks;
    hooks.run = [&](TeachingSession& session) { return progress.run(session); };
    hooks.before = [&](int) { progress.next(); };
    TaughtBatch run = teachAll(s, batch, list, hooks);
    TaughtMotion out{{}, run.armFeatures};
    std::vector<std::vector<GraspRun>> runs(objects.size());
    for (size_t k = 0; k < objects.size(); ++k) {
        TaughtObject t{objects[k].name, {}};
        for (SessionOutcome& grasp : run.objects[k]) {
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
void countFalseMatchSources(AspectsView& row, const Recognition& rec, const TestFrame& frame) {
    std::set<int> detectedObjects;
    for (const Detection& d : rec.detections) detectedObjects.insert(d.objectIndex);
    for (size_t i = 0; i < frame.truthObject.size(); ++i) {
        if (!frame.truthObject[i].empty() || rec.recognizedObject[i] < 0) continue;
        if (rec.confirmedObject[i] >= 0) ++row.falseInliers;
        else if (detectedObjects.count(rec.recognizedObject[i])) ++row.falseBesideDetection;
        else ++row.falseWithoutDetection;
    }
}

// One view's row, its figures added to its object's tally.
AspectsView viewRow(const std::string& motion, const View& v, const std::string& name, const FrameScore& score,
                    const TestFrame& frame, int minMatches, ObjectTally& tally) {
    AspectsView row;
    row.motion = motion, row.object = name, row.yaw_deg = v.yaw, row.pitch_deg = v.pitch;
    // A view that shows none of the object's features (a bare face turned to the camera) has no
    // fraction to score, and is left out of the least over yaw.
    const bool scored = score.objectFeatures > 0;
    const double detected = scored ? double(score.recognisedRight) / score.objectFeatures : 0.0;
    if (scored) row.detected = detected;
    row.falseFraction = score.backgroundFeatures ? double(score.falseMatches) / score.backgroundFeatures : 0.0;
    row.objectFeatures = score.objectFeatures, row.falseMatches = score.falseMatches;
    countFalseMatchSources(row, score.recognition, frame);
    for (const Detection& d : score.recognition.detections) {
        if (d.object != name || !d.pose) continue;
        // The model's frame is the gripper's: the detection's pose is the object's.
        Eigen::Isometry3d error = v.cameraFromObject.inverse() * *d.pose;
        double mm = error.translation().norm() * 1000, deg = Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI;
        row.poseError_mm = mm, row.poseError_deg = deg, row.inliers = d.inliers;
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

AspectsObjectSummary objectSummary(const std::string& motion, const std::string& name, const TaughtObject& taught,
                                   const ObjectTally& t) {
    AspectsObjectSummary s;
    s.motion = motion, s.object = name;
    for (const auto& [yaw, counts] : t.atYaw)
        s.minDetectedOverYaw = std::min(s.minDetectedOverYaw.value_or(1.0), double(counts.second) / counts.first);
    s.snapshots = taught.snapshots.size(), s.grasps = taught.graspStarts.size() + 1;
    s.minDetectedAtPitch0 = t.worstYaw, s.minDetectedAtPitch0Confirmable = t.worstConfirmable;
    s.levelViewsTooFewFeatures = t.unconfirmable;
    s.medianPoseError_mm = medianOf(t.errorsMm), s.medianPoseError_deg = medianOf(t.errorsDeg);
    s.posedViews = t.errorsMm.size();
    return s;
}

std::string summaryLine(const AspectsObjectSummary& s, int minMatches) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "  %-10s %-8s %3zu snapshots: least detected over yaw %.3f (every pitch together), at pitch 0 %.3f (%.3f over the "
                  "views with %d features or more), median pose error %.1f mm %.1f deg (%zu views with a pose)",
                  s.motion.c_str(), s.object.c_str(), s.snapshots, s.minDetectedOverYaw.value_or(NAN),
                  s.minDetectedAtPitch0.value_or(NAN), s.minDetectedAtPitch0Confirmable.value_or(NAN), minMatches,
                  s.medianPoseError_mm.value_or(NAN), s.medianPoseError_deg.value_or(NAN), s.posedViews);
    return line;
}

// One motion's model recognised in every view: the rows, and the summary per object and in all.
AspectsMotion scoreMotion(const std::string& motion, const TaughtMotion& taught, const Settings& s,
                          const std::vector<sim::Fig8Object>& objects, const std::vector<View>& views,
                          const std::vector<TestFrame>& frames, ExperimentProgress& progress) {
    Recognizer recognizer(featureSetOf(taught.objects, 0, taught.arm.descriptors), s.recog);
    // Each view recognised once: the set's figures and each view's, with its detections.
    std::vector<FrameScore> perView;
    TestSetScore all = scoreTestSet(recognizer, frames, &perView);
    std::map<size_t, ObjectTally> tallies;
    AspectsMotion out;
    out.motion = motion;
    for (size_t k = 0; k < views.size(); ++k) {
        const View& v = views[k];
        out.views.push_back(viewRow(motion, v, objects[v.object].name, perView[k], frames[k], s.recog.min_matches, tallies[v.object]));
        out.maxFalsePerView = std::max(out.maxFalsePerView, out.views.back().falseFraction);
    }
    for (size_t k = 0; k < objects.size(); ++k) {
        out.objects.push_back(objectSummary(motion, objects[k].name, taught.objects[k], tallies[k]));
        progress.report(summaryLine(out.objects.back(), s.recog.min_matches));
    }
    out.detected = all.detected.mean, out.falseRate = all.falseRate;
    char line[200];
    std::snprintf(line, sizeof line, "  %-10s all views: detected %.3f, false %.4f (%.4f in the view with most)", motion.c_str(),
                  out.detected, out.falseRate, out.maxFalsePerView);
    progress.report(line);
    return out;
}

}  // namespace

void AspectsOptions::validate() const {
    if (objects < 1) throw Error("--objects must be at least 1");
    if (!(yawStep_deg >= 1 && yawStep_deg <= 360)) throw Error("--yaw-step must be in [1, 360] deg");
    if (pitches_deg.empty()) throw Error("--pitches needs at least one angle");
    for (double p : pitches_deg)
        if (std::abs(p) > 75) throw Error("--pitches: " + std::to_string(p) + " deg is beyond the arm's tilt limit of 75 deg");
    if (motions.empty()) throw Error("--motions needs at least one motion");
    for (const auto& m : motions)
        if (m != "square" && m != "turn" && m != "all-aspect") throw Error("--motions: unknown motion '" + m + "' (square, turn, all-aspect)");
    if (grasps.empty()) throw Error("--grasps needs at least one grasp");
    if (views != "free" && views != "held") throw Error("--views: '" + views + "' is neither free nor held");
    if (outDir.empty()) return;
    if (fs::exists(testSetPath(outDir))) throw Error(testSetPath(outDir) + " exists: aspects writes a fresh test set");
    for (const auto& m : motions)
        if (fs::exists(motionDatabase(outDir, m))) throw Error(motionDatabase(outDir, m) + " exists: aspects writes fresh databases");
}

std::vector<double> AspectsOptions::yaws_deg() const {
    std::vector<double> yaws;
    for (double y = 0; y < 360 - 1e-9; y += yawStep_deg) yaws.push_back(y);
    return yaws;
}

std::vector<sim::GraspAngles> AspectsOptions::graspsOf(const std::string& motion) const {
    return motion == "square" ? std::vector<sim::GraspAngles>{{0.0, 0.0}} : grasps;
}

AspectsResult runAspects(const AspectsOptions& o, Settings& settings, const ExperimentHooks& hooks) {
    o.validate();
    const Settings& given = settings;
    struct GiveMotionBack {
        Settings& s;
        std::string motion;
        ~GiveMotionBack() { s.sim.motion = motion; }
    } giveBack{settings, settings.sim.motion};
    std::optional<db::ObjectDatabase> testSet;
    if (!o.outDir.empty()) {
        fs::create_directories(o.outDir);
        testSet.emplace(testSetPath(o.outDir), db::ObjectDatabase::Access::ReadWrite);
    }
    auto textures = sim::loadTextures(settings.sim, sim::loadScene(settings.sim));
    std::vector<sim::Fig8Object> objects;
    for (int i = 0; i < o.objects; ++i) objects.push_back({"cube " + std::to_string(i), "cube", i});
    int steps = o.objects * int(o.yaws_deg().size() * o.pitches_deg.size());
    for (const auto& m : o.motions) steps += 1 + o.objects * int(o.graspsOf(m).size());
    ExperimentProgress progress(hooks, "aspects", steps);  // the views, then per motion the arm and each grasp

    std::vector<View> views;
    std::vector<TestFrame> frames;  // one per view
    renderViews(o, settings, objects, textures, testSet ? &*testSet : nullptr, progress, views, frames);
    AspectsResult result;
    result.options = o;
    result.seed = given.sim.seed, result.stereoMode = given.stereo.mode, result.nativeRate = kNativeRate;
    // The turning motions take a snapshot every snapshot.turn_interval_frames (3), not the
    // paper's 5, by the product's own snapshot rule: the square never turns and keeps the 5.
    result.turnIntervalFrames = given.snapshot.turn_interval_frames;
    result.textures = given.sim.textures.empty() ? "procedural" : given.sim.textures;
    for (const std::string& motion : o.motions) {
        settings.sim.motion = motion;  // the arm training and every object of this motion
        TaughtMotion taught = teachMotion(o, motion, settings, objects, textures, progress);
        result.motions.push_back(scoreMotion(motion, taught, settings, objects, views, frames, progress));
    }
    if (!o.outDir.empty()) {
        result.testset = testSetPath(o.outDir);
        for (const auto& m : o.motions) result.databases[m] = motionDatabase(o.outDir, m);
    }
    return result;
}

namespace {

nlohmann::json orNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json viewJson(const AspectsView& v) {
    nlohmann::json row = {{"motion", v.motion}, {"object", v.object}, {"yaw_deg", v.yaw_deg}, {"pitch_deg", v.pitch_deg},
                          {"detected", orNull(v.detected)}, {"false", v.falseFraction}, {"object_features", v.objectFeatures},
                          {"false_matches", v.falseMatches}, {"pose_error_mm", orNull(v.poseError_mm)},
                          {"pose_error_deg", orNull(v.poseError_deg)}, {"false_inliers", v.falseInliers},
                          {"false_beside_detection", v.falseBesideDetection}, {"false_without_detection", v.falseWithoutDetection}};
    if (v.inliers) row["inliers"] = *v.inliers;
    return row;
}

nlohmann::json objectJson(const AspectsObjectSummary& s) {
    return {{"motion", s.motion}, {"object", s.object}, {"min_detected_over_yaw", orNull(s.minDetectedOverYaw)},
            {"snapshots", s.snapshots}, {"grasps", s.grasps},
            {"min_detected_over_yaw_at_pitch_0", orNull(s.minDetectedAtPitch0)},
            {"min_detected_over_yaw_at_pitch_0_confirmable", orNull(s.minDetectedAtPitch0Confirmable)},
            {"level_views_too_few_features", s.levelViewsTooFewFeatures},
            {"median_pose_error_mm", orNull(s.medianPoseError_mm)}, {"median_pose_error_deg", orNull(s.medianPoseError_deg)},
            {"posed_views", s.posedViews}};
}

}  // namespace

nlohmann::json toJson(const AspectsResult& r) {
    nlohmann::json rows = nlohmann::json::array(), summary = nlohmann::json::array(), grasps = nlohmann::json::array();
    for (const AspectsMotion& m : r.motions) {
        for (const AspectsView& v : m.views) rows.push_back(viewJson(v));
        for (const AspectsObjectSummary& s : m.objects) summary.push_back(objectJson(s));
        summary.push_back({{"motion", m.motion}, {"object", "all"}, {"detected", m.detected}, {"false", m.falseRate},
                           {"max_false_per_view", m.maxFalsePerView}});
    }
    for (const auto& g : r.options.grasps) grasps.push_back({{"yaw_deg", g.yaw_deg}, {"pitch_deg", g.pitch_deg}});
    nlohmann::json doc = {{"experiment", "aspects"}, {"objects", r.options.objects}, {"yaw_step_deg", r.options.yawStep_deg},
                          {"pitches_deg", r.options.pitches_deg}, {"grasps", grasps}, {"views", r.options.views},
                          {"seed", r.seed}, {"stereo_mode", r.stereoMode}, {"native_rate", r.nativeRate},
                          {"turn_interval_frames", r.turnIntervalFrames}, {"textures", r.textures},
                          {"rows", rows}, {"summary", summary},
                          {"criteria", {{"min_detected_every_yaw", 0.6}, {"max_false", 0.01}, {"median_pose_error_mm", 10}, {"median_pose_error_deg", 5}}}};
    if (!r.testset.empty()) doc["testset"] = r.testset;
    if (!r.databases.empty()) doc["databases"] = r.databases;
    return doc;
}

}  // namespace heft::hw::experiments
