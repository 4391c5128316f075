// recognize-eval: recognition on a folder of photographs scored against outlines (precision and
// recall over image x object instance), or on a labelled test set whose masks give the outlines.
// The database is loaded and indexed once for all images.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "app/recognition_output.h"
#include "core/db/feature_subset.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/eval/image_recognition_eval.h"
#include "core/recog/stereo_scene.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>

namespace heft::app {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void drawScore(const std::string& path, cv::Mat image, const TruthImage& truth, const ImageScore& score) {
    const int thick = std::max(2, std::max(image.cols, image.rows) / 400);
    const double font = std::max(0.6, std::max(image.cols, image.rows) / 1200.0);
    auto poly = [&](const std::vector<cv::Point2f>& outline, cv::Scalar colour, const std::string& label) {
        if (outline.size() < 3) return;
        std::vector<cv::Point> p(outline.begin(), outline.end());
        cv::polylines(image, p, true, colour, thick, cv::LINE_AA);
        cv::Point at = p[0] + cv::Point(thick * 2, int(30 * font));
        cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, font, {0, 0, 0}, thick * 3, cv::LINE_AA);
        cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, font, colour, thick, cv::LINE_AA);
    };
    for (int k : score.missed) poly(truth.instances[size_t(k)].outline, {160, 160, 160}, "missed " + truth.instances[size_t(k)].object);
    for (const auto& d : score.detections)
        poly(d.outline, d.correct ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 0, 255),
             d.object + " (" + std::to_string(d.inliers) + ")");
    if (!cv::imwrite(path, image)) throw Error("cannot write " + path);
}

struct Case {
    TruthImage truth;
    cv::Mat image;  // test sets carry their pixels; photographs are read one at a time
};

// --holdout K: every K-th product of the truth (by name) left out of the database, scored in the
// same run on the same photos: its photos then show only unknown products.
struct Holdout {
    int k = 0;
    std::vector<std::string> heldOut;
    std::unique_ptr<Recognizer> recognizer;
    EvalTotals totals;
    int photos = 0, photosWithDetection = 0;

    static std::vector<std::string> everyKth(const std::vector<Case>& cases, int k) {
        std::set<std::string> products;
        for (const auto& c : cases)
            for (const auto& i : c.truth.instances)
                if (!i.object.empty()) products.insert(i.object);
        std::vector<std::string> sorted(products.begin(), products.end()), out;
        for (size_t i = size_t(k) - 1; i < sorted.size(); i += size_t(k)) out.push_back(sorted[i]);
        if (out.empty())
            throw Error("--holdout " + std::to_string(k) + ": the truth names " + std::to_string(sorted.size()) +
                        " products, fewer than " + std::to_string(k));
        return out;
    }

    void score(const TruthImage& truth, const SceneFeatures& scene, double minIoU) {
        const TruthImage unknown = withObjectsUnknown({truth}, heldOut).front();
        const Recognition r = recognizer->recognize(scene);
        addScore(totals, unknown, scoreImage(unknown, r.detections, minIoU));
        bool shown = false;
        for (const auto& i : truth.instances) shown |= std::find(heldOut.begin(), heldOut.end(), i.object) != heldOut.end();
        if (shown) ++photos, photosWithDetection += !r.detections.empty();
    }

    nlohmann::json json() const {
        return {{"k", k}, {"held_out", heldOut}, {"precision", totals.precision()}, {"recall", totals.recall()},
                {"held_out_photos", photos}, {"held_out_photos_with_detection", photosWithDetection},
                {"detections", totals.detections}, {"correct", totals.correct}, {"false", totals.falseDetections},
                {"duplicates", totals.duplicates}, {"known_instances", totals.knownInstances}};
    }
};

}  // namespace

namespace {

// The images to score: a test set's labelled images, or photographs with a truth file; every one
// readable before any work (a bad file fails at once, not after an hour).
std::vector<Case> loadCases(const Args& args, const std::vector<std::string>& objectNames, bool fromTestSet) {
    std::vector<Case> cases;
    if (fromTestSet) {
        db::ObjectDatabase testset(args.require("testset"), db::ObjectDatabase::Access::ReadOnly);
        for (auto& im : testset.testImages(true)) {
            if (im.labels.empty()) continue;
            std::vector<std::pair<int, std::string>> objects;
            for (const auto& [v, c] : im.classes)
                if (c.kind == "object") objects.emplace_back(v, c.object);
            Case c{truthFromLabels(im.name, im.labels, objects, objectNames), im.left};
            c.truth.path = args.require("testset") + "#" + im.name;
            cases.push_back(std::move(c));
        }
        if (cases.empty()) throw Error(args.require("testset") + ": no labelled test image");
    } else {
        for (auto& t : loadImageTruth(args.require("truth"), args.require("images"), objectNames))
            cases.push_back({std::move(t), {}});
    }
    // Every image is readable before any work: a bad file fails at once, not after an hour.
    for (const auto& c : cases)
        if (c.image.empty() && !cv::haveImageReader(c.truth.path))
            throw Error(c.truth.path + ": not an image format OpenCV reads");

    return cases;
}

// One image's entry of the JSON: its detections with their verdicts, the instances missed, the
// rejections worth reading, the timings.
nlohmann::json imageJson(const TruthImage& truth, const cv::Mat& image, const SceneFeatures& scene, const ImageScore& score,
                         const Recognition& r, int minMatches, double sift_ms, double regions_ms) {
    nlohmann::json dets = nlohmann::json::array(), missed = nlohmann::json::array(), rejected = nlohmann::json::array();
    for (size_t k = 0; k < score.detections.size(); ++k) {
        const auto& d = score.detections[k];
        nlohmann::json j = {{"object", d.object}, {"verdict", d.correct ? "correct" : d.duplicate ? "duplicate" : "false"}, {"iou", d.iou},
                            {"inliers", d.inliers}, {"log10_nfa", d.logNfa}, {"corners", outlineJson(d.outline)},
                            {"matches", r.detections[k].matches}, {"evidence", r.detections[k].evidence}};
        if (std::isfinite(r.detections[k].layoutDistance)) j["layout_distance"] = r.detections[k].layoutDistance;
        if (d.truth >= 0) j["truth_instance"] = d.truth;
        dets.push_back(j);
    }
    for (int k : score.missed)
        missed.push_back({{"object", truth.instances[size_t(k)].object}, {"truth_instance", k},
                          {"corners", outlineJson(truth.instances[size_t(k)].outline)}});
    for (const auto& d : r.rejected) {
        // A stray match or two is noise; a layout region's nearest picture is each region's answer.
        if (d.evidence != "layout" && d.matches < std::max(4, minMatches)) continue;
        nlohmann::json j = {{"object", d.object}, {"matches", d.matches}, {"inliers", d.inliers},
                            {"evidence", d.evidence}, {"reason", d.rejectedBecause},
                            {"stage", d.rejectedBy}};
        if (std::isfinite(d.logNfa)) j["log10_nfa"] = d.logNfa;
        if (!d.corners.empty()) j["corners"] = outlineJson(d.corners);
        rejected.push_back(j);
    }
    return {{"image", truth.name}, {"path", truth.path}, {"width", image.cols}, {"height", image.rows},
                        {"scene_features", scene.points.size()}, {"known_instances", score.known},
                        {"detections", dets}, {"missed", missed},
                        {"unknown_with_detection", score.unknownCovered.size()}, {"rejected", rejected},
                        {"timings_ms", {{"sift", sift_ms}, {"layout_regions", regions_ms}, {"match", r.match_ms}, {"geometry", r.geometry_ms}}}};
}

// The figures on stdout: totals, the held-out products, the timings (per image: means).
void printEvalSummary(const EvalTotals& totals, const Holdout& holdout, double load_ms, double index_ms, const std::string& indexSource,
                      double sift_ms, double regions_ms, double match_ms, double geometry_ms) {
    std::printf("%d images, %d known instances: %d detections, %d correct, %d false, %d missed\n", totals.images,
                totals.knownInstances, totals.detections, totals.correct, totals.falseDetections, totals.missed);
    std::printf("precision %.3f, recall %.3f; %d of %d objects not in the database got a detection\n", totals.precision(),
                totals.recall(), totals.unknownCovered, totals.unknownInstances);
    if (holdout.k)
        std::printf("every %d-th product held out (%zu): precision %.3f, recall %.3f; %d of their %d photos got a detection\n",
                    holdout.k, holdout.heldOut.size(), holdout.totals.precision(), holdout.totals.recall(),
                    holdout.photosWithDetection, holdout.photos);
    std::printf("load %.0f ms, index %.0f ms (%s), per image: SIFT %.0f ms, layout regions %.0f ms, matching %.0f ms, "
                "geometry %.0f ms\n", load_ms, index_ms, indexSource.c_str(), sift_ms,
                regions_ms, match_ms, geometry_ms);
}

// --holdout K: every K-th product left out of the database (0: none).
int holdoutFrom(const Args& args, bool fromTestSet) {
    if (!args.has("holdout")) return 0;
    const int k = args.getInt("holdout", 0);
    if (k < 2 || k > 1000) throw Error("--holdout must be 2 to 1000 (every K-th product left out), got " + args.get("holdout", ""));
    if (fromTestSet) throw Error("--holdout scores photographs against a truth file: give --images DIR --truth TRUTH.json");
    return k;
}

}  // namespace

int runRecognizeEval(int argc, char** argv) {
    Args args = argsFor("recognize-eval", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    const std::string dbPath = args.require("db"), jsonPath = args.require("json");
    const double minIoU = args.getDouble("iou", 0.5);
    if (!(minIoU > 0 && minIoU <= 1)) throw Error("--iou must be in (0, 1], got " + args.get("iou", ""));
    const bool fromTestSet = args.has("testset");
    if (fromTestSet == (args.has("images") || args.has("truth")))
        throw Error("give either --images DIR --truth TRUTH.json or --testset T");
    const std::string drawDir = args.get("draw", "");
    Holdout holdout;
    holdout.k = holdoutFrom(args, fromTestSet);
    makeDrawFolder(drawDir);

    auto t0 = Clock::now();
    db::ObjectDatabase database(dbPath, db::ObjectDatabase::Access::ReadOnly);
    // load: the library opened (its feature store mapped, or the features read and prepared) and
    // indexed; index: the held-out library's own recognizer, built from the database's features.
    std::unique_ptr<Recognizer> opened = openRecognizer(database, settings.recog);
    const Recognizer& recognizer = *opened;
    const double load_ms = msSince(t0);
    std::vector<Case> cases = loadCases(args, recognizer.objectNames(), fromTestSet);

    auto t1 = Clock::now();
    if (holdout.k) {
        holdout.heldOut = Holdout::everyKth(cases, holdout.k);
        // Its own index: the one beside the database holds every object.
        holdout.recognizer = std::make_unique<Recognizer>(
            db::withoutObjects(database.objectFeatures(), std::set<std::string>(holdout.heldOut.begin(), holdout.heldOut.end())),
            settings.recog);
    }
    const double index_ms = msSince(t1);

    EvalTotals totals;
    nlohmann::json perImage = nlohmann::json::array();
    double siftSum = 0, regionsSum = 0, matchSum = 0, geometrySum = 0;
    for (size_t n = 0; n < cases.size(); ++n) {
        const TruthImage& truth = cases[n].truth;
        progress("recognize-eval: " + truth.name + " (" + std::to_string(n + 1) + "/" + std::to_string(cases.size()) + ")");
        cv::Mat image = cases[n].image.empty() ? readPhoto(truth.path) : cases[n].image;
        auto ts = Clock::now();
        double regions_ms = 0;
        SceneFeatures scene = imageSceneOf(image, settings.sift, recognizer.layoutQuads(), &regions_ms);
        const double sift_ms = msSince(ts) - regions_ms;
        Recognition r = recognizer.recognize(scene);
        ImageScore score = scoreImage(truth, r.detections, minIoU);
        addScore(totals, truth, score);
        if (holdout.k) holdout.score(truth, scene, minIoU);
        siftSum += sift_ms, regionsSum += regions_ms, matchSum += r.match_ms, geometrySum += r.geometry_ms;

        perImage.push_back(imageJson(truth, image, scene, score, r, settings.recog.min_matches, sift_ms, regions_ms));
        if (!drawDir.empty()) drawScore((std::filesystem::path(drawDir) / (truth.name + ".jpg")).string(), image.clone(), truth, score);
    }
    progressDone();
    const double images = double(std::max<size_t>(1, cases.size()));
    nlohmann::json doc = {
        {"database", dbPath}, {"objects_in_database", recognizer.objectNames().size()},
        {"database_features", recognizer.featureCount()}, {"index_source", recognizer.indexSource()},
        {"index_library", recognizer.indexLibrary()},
        {"feature_store", recognizer.storeSource()}, {"iou", minIoU},
        {"scoring", fromTestSet ? std::string("outline") : truthScoring([&] {
             std::vector<TruthImage> t;
             for (const auto& c : cases) t.push_back(c.truth);
             return t;
         }())},
        {"images", totals.images},
        {"known_instances", totals.knownInstances}, {"unknown_instances", totals.unknownInstances},
        {"detections", totals.detections}, {"correct", totals.correct}, {"false", totals.falseDetections},
        {"missed", totals.missed}, {"unknown_with_detection", totals.unknownCovered}, {"duplicates", totals.duplicates},
        {"precision", totals.precision()}, {"recall", totals.recall()},
        {"timings_ms", {{"load", load_ms}, {"index", index_ms},
                        {"per_image", {{"sift", siftSum / images}, {"layout_regions", regionsSum / images}, {"match", matchSum / images}, {"geometry", geometrySum / images}}}}},
        {"per_image", perImage}};
    if (holdout.k) doc["holdout"] = holdout.json();
    writeJson(doc, jsonPath);
    printEvalSummary(totals, holdout, load_ms, index_ms, recognizer.indexSource(), siftSum / images, regionsSum / images,
                     matchSum / images, geometrySum / images);
    return 0;
}

}  // namespace heft::app
