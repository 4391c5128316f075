// recognize: find learned objects in an image, a folder of images or a stereo pair.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "app/recognition_output.h"
#include "app/image_folder.h"
#include "app/recognize_stream.h"
#include "core/calibration.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/stereo_scene.h"
#include "core/sift_features.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>

namespace heft::app {

namespace {

void draw(const std::string& path, cv::Mat image, const SceneFeatures& scene, const Recognition& r) {
    for (size_t i = 0; i < scene.points.size(); ++i)
        if (r.recognizedObject[i] >= 0) cv::circle(image, scene.points[i], 3, {255, 120, 0}, 1, cv::LINE_AA);
        else if (r.matchedObject[i] >= 0) cv::circle(image, scene.points[i], 2, {0, 200, 255}, 1, cv::LINE_AA);
    for (const auto& d : r.detections) {
        for (int i : d.inlierFeatures) cv::circle(image, scene.points[size_t(i)], 3, {0, 255, 0}, 2, cv::LINE_AA);
        cv::Point2f at = d.inlierFeatures.empty() ? cv::Point2f(10, 20) : scene.points[size_t(d.inlierFeatures[0])];
        if (!d.corners.empty()) {
            std::vector<cv::Point> poly(d.corners.begin(), d.corners.end());
            cv::polylines(image, poly, true, {0, 255, 0}, 2, cv::LINE_AA);
            at = d.corners[0];
        }
        cv::putText(image, d.object + " (" + std::to_string(d.inliers) + ")", at, cv::FONT_HERSHEY_SIMPLEX, 0.6,
                    {0, 255, 0}, 2, cv::LINE_AA);
    }
    if (!cv::imwrite(path, image)) throw Error("cannot write " + path);
}

}  // namespace

namespace {

nlohmann::json recognitionJson(const Recognition& r, const SceneFeatures& scene) {
    nlohmann::json doc = {{"scene_features", scene.points.size()}, {"detections", nlohmann::json::array()},
                          {"rejected", nlohmann::json::array()},
                          {"timings_ms", {{"match", r.match_ms}, {"geometry", r.geometry_ms}}}};
    for (const auto& d : r.detections) doc["detections"].push_back(detectionJson(d, scene));
    for (const auto& d : r.rejected) doc["rejected"].push_back(detectionJson(d, scene));
    return doc;
}

void printRecognition(const std::string& prefix, const Recognition& r, const SceneFeatures& scene, bool withRejected) {
    for (const auto& d : r.detections)
        if (d.evidence == "layout")
            std::printf("%sdetected '%s' by its layout: distance %.3f, log10 NFA %.1f\n", prefix.c_str(), d.object.c_str(),
                        d.layoutDistance, d.logNfa);
        else
            std::printf("%sdetected '%s': %d matches, %d inliers\n", prefix.c_str(), d.object.c_str(), d.matches, d.inliers);
    if (withRejected)
        for (const auto& d : r.rejected)
            std::printf("%srejected '%s': %d matches (%s)\n", prefix.c_str(), d.object.c_str(), d.matches, d.rejectedBecause.c_str());
    if (r.detections.empty()) std::printf("%sno object detected among %zu scene features\n", prefix.c_str(), scene.points.size());
}

// recognize --images DIR: the database indexed once, every image of the folder recognised.
int recognizeFolder(const Args& args, hw::Settings& settings, const db::ObjectDatabase& database) {
    std::vector<SkippedEntry> skipped;
    auto files = imagesIn(args.require("images"), skipped);
    std::string drawDir = args.get("draw", "");
    makeDrawFolder(drawDir);
    const std::unique_ptr<Recognizer> opened = openRecognizer(database, settings.recog);
    const Recognizer& recognizer = *opened;
    nlohmann::json images = nlohmann::json::array();
    for (const auto& f : files) {
        cv::Mat shown;
        try {
            shown = readPhoto(f.string());
        } catch (const Error& e) {  // one bad photo among many: said, and the others recognised
            skipped.push_back({f.string(), e.what()});
            continue;
        }
        SceneFeatures scene = imageSceneOf(shown, settings.sift, recognizer.layoutQuads());
        Recognition r = recognizer.recognize(scene);
        nlohmann::json j = recognitionJson(r, scene);
        j["image"] = f.string();
        images.push_back(std::move(j));
        if (!drawDir.empty()) draw((std::filesystem::path(drawDir) / (f.stem().string() + ".jpg")).string(), shown.clone(), scene, r);
        printRecognition(f.filename().string() + ": ", r, scene, false);
    }
    std::sort(skipped.begin(), skipped.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
    nlohmann::json skippedJson = nlohmann::json::array();
    for (const auto& e : skipped) {
        std::fprintf(stderr, "heft recognize: skipped %s: %s\n", e.file.c_str(), e.reason.c_str());
        skippedJson.push_back({{"file", e.file}, {"reason", e.reason}});
    }
    if (images.empty()) throw Error(args.require("images") + ": none of its images could be read (each is named above)");
    writeJson({{"database", args.require("db")}, {"objects_in_database", recognizer.objectNames().size()},
               {"index_source", recognizer.indexSource()}, {"index_library", recognizer.indexLibrary()},
               {"feature_store", recognizer.storeSource()},
               {"database_features", recognizer.featureCount()}, {"images", images}, {"skipped", skippedJson}},
              args.require("json"));
    return 0;
}

}  // namespace

int runRecognize(int argc, char** argv) {
    Args args = argsFor("recognize", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    const int sources = int(args.has("image")) + int(args.has("images")) + int(args.has("left") || args.has("right")) +
                        int(args.has("source"));
    if (sources != 1) throw Error("give one of --image I, --images DIR, --left L --right R --calib C, or --source CAMERA");
    args.require("json");
    db::ObjectDatabase database(args.require("db"), db::ObjectDatabase::Access::ReadOnly);
    if (args.has("images")) return recognizeFolder(args, settings, database);
    if (args.has("source")) return recognizeStream(args, settings, database);
    for (const char* o : {"hand-eye", "serve", "frames"})
        if (args.has(o)) throw Error(std::string("--") + o + " goes with --source (a stream recognised continuously)");
    SceneFeatures scene;
    cv::Mat shown;
    if (args.has("image")) {
        shown = readPhoto(args.require("image"));
    } else {
        cv::Mat left = readImage(args.require("left"), cv::IMREAD_COLOR), right = readImage(args.require("right"), cv::IMREAD_COLOR);
        StereoCalibration calib = StereoCalibration::load(args.require("calib"), left.size());
        cv::Mat l, r;
        calib.rectify(left, right, l, r);
        StereoFeatureSet set = StereoFeatureExtractor(settings.sift, settings.stereo, calib).process(l, r);
        scene = stereoScene(set, calib.fx(), l.size());
        shown = l;
    }
    const auto t1 = std::chrono::steady_clock::now();
    const std::unique_ptr<Recognizer> opened = openRecognizer(database, settings.recog);
    const Recognizer& recognizer = *opened;
    const auto t2 = std::chrono::steady_clock::now();
    // An image's regions for the layout check only where the database can use them.
    if (args.has("image")) scene = imageSceneOf(shown, settings.sift, recognizer.layoutQuads());
    scene.imageSize = shown.size();
    const auto t3 = std::chrono::steady_clock::now();
    Recognition r = recognizer.recognize(scene);
    nlohmann::json doc = recognitionJson(r, scene);
    // What opening the library costs beside the photo's own work (issue 44's figures).
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    doc["timings_ms"]["open"] = ms(t1, t2);
    doc["timings_ms"]["scene"] = ms(t2, t3);
    doc["database"] = args.require("db");
    doc["objects_in_database"] = recognizer.objectNames().size();
    doc["index_source"] = recognizer.indexSource();
    doc["index_library"] = recognizer.indexLibrary();
    doc["feature_store"] = recognizer.storeSource();
    doc["database_features"] = recognizer.featureCount();
    writeJson(doc, args.require("json"));
    if (args.has("draw")) draw(args.require("draw"), shown.clone(), scene, r);
    printRecognition("", r, scene, true);
    return 0;
}

}  // namespace heft::app
