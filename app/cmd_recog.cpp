// learn-image and recognize: teach an object from one image, and find learned objects in an
// image or a stereo pair.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "app/recognition_output.h"
#include "app/recognize_stream.h"
#include "core/calibration.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/stereo_scene.h"
#include "core/sift_features.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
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

// The learned image as kept in the database: at most 512 px on its longer side (the layout check
// reads 16 x 16 cells of it; the object browser shows it), JPEG at quality 90.
std::vector<unsigned char> pictureJpeg(const cv::Mat& image) {
    constexpr double kPictureSide_px = 512;
    const double s = std::min(1.0, kPictureSide_px / std::max(image.cols, image.rows));
    cv::Mat small;
    cv::resize(image, small, cv::Size(), s, s, cv::INTER_AREA);
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
    return jpeg;
}

}  // namespace

int runLearnImage(int argc, char** argv) {
    Args args = argsFor("learn-image", argc, argv);
    args.refuseTogether("replace", "add");
    hw::Settings settings;
    applySettings(settings, args);
    std::string path = args.require("db"), name = args.require("name"), imagePath = args.require("image");
    if (name.empty()) throw Error("--name needs a name");
    cv::Mat image = readPhoto(imagePath);
    cv::Mat mask;
    if (args.has("mask")) {
        mask = readImage(args.require("mask"), cv::IMREAD_GRAYSCALE);
        if (mask.size() != image.size())
            throw Error(args.require("mask") + ": the mask is " + std::to_string(mask.cols) + "x" +
                        std::to_string(mask.rows) + ", the image " + std::to_string(image.cols) + "x" +
                        std::to_string(image.rows));
    }
    db::ObjectDatabase database(path, db::ObjectDatabase::Access::ReadWrite);
    if (database.taught(name) && !args.has("replace") && !args.has("add"))
        throw Error(path + " already holds an object named '" + name + "' (--replace re-teaches it, --add adds this view)");

    ImageFeatures features = SiftExtractor(settings.sift).extract(image);
    Snapshot view;
    view.imageSize = image.size();
    std::vector<int> kept;
    for (size_t i = 0; i < features.keypoints.size(); ++i) {
        const cv::KeyPoint& k = features.keypoints[i];
        if (!mask.empty() && mask.at<uint8_t>(cv::Point(int(k.pt.x), int(k.pt.y))) == 0) continue;
        SnapshotFeature f;
        f.feature.left = f.feature.right = k;
        f.feature.xRight = NAN;
        f.feature.position_m = Eigen::Vector3d::Constant(NAN);
        f.trajectoryId = int64_t(i);
        f.label = FeatureLabel::Object;
        view.features.push_back(f);
        kept.push_back(int(i));
    }
    if (view.features.size() < 4) throw Error(imagePath + ": only " + std::to_string(view.features.size()) +
                                              " SIFT features in the object's region; nothing was stored");
    if (mask.empty()) view.imageJpeg = pictureJpeg(image);  // the whole image is the object: its layout (core/recog/layout.h)
    view.descriptors.create(int(kept.size()), features.descriptors.cols, CV_32F);
    for (size_t i = 0; i < kept.size(); ++i) features.descriptors.row(kept[i]).copyTo(view.descriptors.row(int(i)));
    database.storeSession({db::SessionKind::Image, name, imagePath, settings.json(), 1, 0}, {view},
                          args.has("add") ? db::ObjectDatabase::OtherSessions::Keep : db::ObjectDatabase::OtherSessions::Replace);
    std::printf("learned '%s' from %s: %zu features -> %s\n", name.c_str(), imagePath.c_str(), view.features.size(),
                path.c_str());
    return 0;
}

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

// An entry of a folder that is not recognised, and why (said on stderr and in the JSON).
struct SkippedEntry {
    std::string file, reason;
};

// Every image file of a folder, by name; every other entry in `skipped`.
std::vector<std::filesystem::path> imagesIn(const std::string& dir, std::vector<SkippedEntry>& skipped) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw Error(dir + ": not a folder of images");
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        std::error_code typeError;
        if (!e.is_regular_file(typeError)) skipped.push_back({e.path().string(), "not a regular file"});
        else if (!cv::haveImageReader(e.path().string())) skipped.push_back({e.path().string(), "not an image OpenCV reads"});
        else out.push_back(e.path());
    }
    if (ec) throw Error(dir + ": cannot list the folder (" + ec.message() + ")");
    std::sort(out.begin(), out.end());
    if (out.empty()) throw Error(dir + ": no image that OpenCV reads");
    return out;
}

// recognize --images DIR: the database indexed once, every image of the folder recognised.
int recognizeFolder(const Args& args, hw::Settings& settings, const db::ObjectDatabase& database) {
    std::vector<SkippedEntry> skipped;
    auto files = imagesIn(args.require("images"), skipped);
    std::string drawDir = args.get("draw", "");
    makeDrawFolder(drawDir);
    const IndexFile indexFile = indexFileBeside(args.require("db"), database.revision());
    Recognizer recognizer(database.objectFeatures(), settings.recog, &indexFile);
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
               {"index_source", recognizer.indexSource()},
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
    const IndexFile indexFile = indexFileBeside(args.require("db"), database.revision());
    Recognizer recognizer(database.objectFeatures(), settings.recog, &indexFile);
    // An image's regions for the layout check only where the database can use them.
    if (args.has("image")) scene = imageSceneOf(shown, settings.sift, recognizer.layoutQuads());
    scene.imageSize = shown.size();
    Recognition r = recognizer.recognize(scene);
    nlohmann::json doc = recognitionJson(r, scene);
    doc["database"] = args.require("db");
    doc["objects_in_database"] = recognizer.objectNames().size();
    doc["index_source"] = recognizer.indexSource();
    doc["database_features"] = recognizer.featureCount();
    writeJson(doc, args.require("json"));
    if (args.has("draw")) draw(args.require("draw"), shown.clone(), scene, r);
    printRecognition("", r, scene, true);
    return 0;
}

}  // namespace heft::app
