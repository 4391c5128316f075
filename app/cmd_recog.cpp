// learn-image and recognize: teach an object from one image, and find learned objects in an
// image or a stereo pair.
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/calibration.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/stereo_scene.h"
#include "core/sift_features.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

namespace heft::app {

namespace {

cv::Mat readImage(const std::string& path, int flags = cv::IMREAD_COLOR) {
    cv::Mat m = cv::imread(path, flags);
    if (m.empty()) throw Error(path + ": cannot read the image (missing, or not an image format OpenCV reads)");
    return m;
}

nlohmann::json matrixJson(const cv::Mat& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < m.rows; ++r) {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < m.cols; ++c) row.push_back(m.at<double>(r, c));
        rows.push_back(row);
    }
    return rows;
}

nlohmann::json detectionJson(const Detection& d, const SceneFeatures& scene) {
    nlohmann::json j = {{"object", d.object}, {"matches", d.matches}, {"view_matches", d.viewMatches},
                        {"inliers", d.inliers}, {"top_down_matches", d.topDownMatches}, {"view", d.view}};
    if (!d.rejectedBecause.empty()) j["reason"] = d.rejectedBecause;
    if (d.pose) {
        Eigen::Matrix3d R = d.pose->linear();
        Eigen::Vector3d t = d.pose->translation();
        j["pose"] = {{"rotation", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
                     {"translation_m", {t.x(), t.y(), t.z()}},
                     {"position_m", {d.position_m->x(), d.position_m->y(), d.position_m->z()}}};
    }
    if (!d.homography.empty()) {
        j["homography"] = matrixJson(d.homography);
        nlohmann::json corners = nlohmann::json::array();
        for (auto p : d.corners) corners.push_back({p.x, p.y});
        j["corners"] = corners;
    }
    // Each inlier as [view x, view y, scene x, scene y].
    nlohmann::json inliers = nlohmann::json::array();
    for (size_t k = 0; k < d.inlierFeatures.size(); ++k) {
        cv::Point2f s = scene.points[size_t(d.inlierFeatures[k])], v = d.inlierViewPoints[k];
        inliers.push_back({v.x, v.y, s.x, s.y});
    }
    j["inlier_matches"] = inliers;
    return j;
}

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

int runLearnImage(int argc, char** argv) {
    Args args(argc, argv, 1, pipelineOptions({"db", "name", "image", "mask"}), {"replace", "add"});
    hw::Settings settings;
    applySettings(settings, args);
    std::string path = args.require("db"), name = args.require("name"), imagePath = args.require("image");
    if (name.empty()) throw Error("--name needs a name");
    cv::Mat image = readImage(imagePath);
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
    view.descriptors.create(int(kept.size()), features.descriptors.cols, CV_32F);
    for (size_t i = 0; i < kept.size(); ++i) features.descriptors.row(kept[i]).copyTo(view.descriptors.row(int(i)));
    int64_t session = database.beginSession(db::SessionKind::Image, name, imagePath, settingsJson(settings).dump());
    database.addSnapshot(session, view);
    database.endSession(session, 1, 0, !args.has("add"));
    std::printf("learned '%s' from %s: %zu features -> %s\n", name.c_str(), imagePath.c_str(), view.features.size(),
                path.c_str());
    return 0;
}

int runRecognize(int argc, char** argv) {
    Args args(argc, argv, 1, pipelineOptions({"db", "image", "left", "right", "calib", "json", "draw"}), {});
    hw::Settings settings;
    applySettings(settings, args);
    db::ObjectDatabase database(args.require("db"), db::ObjectDatabase::Access::ReadOnly);
    SceneFeatures scene;
    cv::Mat shown;
    if (args.has("image") == (args.has("left") || args.has("right")))
        throw Error("give either --image I or --left L --right R --calib C");
    if (args.has("image")) {
        shown = readImage(args.require("image"));
        ImageFeatures f = SiftExtractor(settings.sift).extract(shown);
        for (const auto& k : f.keypoints) scene.points.push_back(k.pt);
        scene.descriptors = f.descriptors;
    } else {
        cv::Mat left = readImage(args.require("left")), right = readImage(args.require("right"));
        StereoCalibration calib = StereoCalibration::load(args.require("calib"), left.size());
        cv::Mat l, r;
        calib.rectify(left, right, l, r);
        StereoFeatureSet set = StereoFeatureExtractor(settings.sift, settings.stereo, calib).process(l, r);
        scene = stereoScene(set, calib.fx(), l.size());
        shown = l;
    }
    scene.imageSize = shown.size();
    Recognizer recognizer(database.objectFeatures(), settings.recog);
    Recognition r = recognizer.recognize(scene);
    nlohmann::json doc = {{"database", args.require("db")}, {"objects_in_database", recognizer.objectNames().size()},
                          {"database_features", recognizer.featureCount()}, {"scene_features", scene.points.size()},
                          {"detections", nlohmann::json::array()}, {"rejected", nlohmann::json::array()},
                          {"timings_ms", {{"match", r.match_ms}, {"geometry", r.geometry_ms}}}};
    for (const auto& d : r.detections) doc["detections"].push_back(detectionJson(d, scene));
    for (const auto& d : r.rejected) doc["rejected"].push_back(detectionJson(d, scene));
    writeJson(doc, args.require("json"));
    if (args.has("draw")) draw(args.require("draw"), shown.clone(), scene, r);
    for (const auto& d : r.detections)
        std::printf("detected '%s': %d matches, %d inliers\n", d.object.c_str(), d.matches, d.inliers);
    for (const auto& d : r.rejected)
        std::printf("rejected '%s': %d matches (%s)\n", d.object.c_str(), d.matches, d.rejectedBecause.c_str());
    if (r.detections.empty()) std::printf("no object detected among %zu scene features\n", scene.points.size());
    return 0;
}

}  // namespace heft::app
