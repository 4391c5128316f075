#include "app/recognition_output.h"
#include "core/io/image_file.h"

#include "core/error.h"
#include "core/recog/stereo_scene.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>

namespace heft::app {

cv::Mat readImage(const std::string& path, int flags) {
    cv::Mat m = readImageFile(path, flags);
    if (m.empty()) throw Error(path + ": cannot read the image (missing, or not an image format OpenCV reads)");
    return m;
}

cv::Mat readPhoto(const std::string& path) {
    cv::Mat m = readImage(path, cv::IMREAD_COLOR);
    // The recognizer works on copies of at most 1600 and 512 px on the longer side: a strip
    // thinner than this would shrink to nothing there.
    constexpr int kMinSide_px = 16, kMaxAspect = 32;
    const int shortSide = std::min(m.cols, m.rows), longSide = std::max(m.cols, m.rows);
    if (shortSide < kMinSide_px || longSide > kMaxAspect * shortSide)
        throw Error(path + ": the image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                    " px; Heft reads images at least " + std::to_string(kMinSide_px) + " px on each side and at most " +
                    std::to_string(kMaxAspect) + " times as long as wide");
    return m;
}

SceneFeatures imageSceneOf(const cv::Mat& image, const SiftParams& sift, const std::optional<QuadParams>& regions,
                           double* regions_ms) {
    SceneFeatures scene = imageScene(SiftExtractor(sift).extract(image), image.size());
    const auto t0 = std::chrono::steady_clock::now();
    if (regions) scene.regions = layoutRegions(image, *regions);
    if (regions_ms) *regions_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return scene;
}

static nlohmann::json matrixJson(const cv::Mat& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < m.rows; ++r) {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < m.cols; ++c) row.push_back(m.at<double>(r, c));
        rows.push_back(row);
    }
    return rows;
}

nlohmann::json outlineJson(const std::vector<cv::Point2f>& outline) {
    nlohmann::json corners = nlohmann::json::array();
    for (auto p : outline) corners.push_back({p.x, p.y});
    return corners;
}

nlohmann::json detectionJson(const Detection& d, const SceneFeatures& scene) {
    nlohmann::json j = {{"object", d.object}, {"matches", d.matches}, {"view_matches", d.viewMatches},
                        {"inliers", d.inliers}, {"top_down_matches", d.topDownMatches}, {"view", d.view}};
    if (std::isfinite(d.logNfa)) j["log10_nfa"] = d.logNfa;
    if (!d.rejectedBecause.empty()) j["reason"] = d.rejectedBecause, j["stage"] = d.rejectedBy;
    if (d.pose) {
        Eigen::Matrix3d R = d.pose->linear();
        Eigen::Vector3d t = d.pose->translation();
        j["pose"] = {{"rotation", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
                     {"translation_m", {t.x(), t.y(), t.z()}},
                     {"position_m", {d.position_m->x(), d.position_m->y(), d.position_m->z()}}};
    }
    j["evidence"] = d.evidence;
    if (std::isfinite(d.layoutDistance)) j["layout_distance"] = d.layoutDistance;
    if (!d.homography.empty()) j["homography"] = matrixJson(d.homography);
    if (!d.corners.empty()) j["corners"] = outlineJson(d.corners);
    // Each inlier as [view x, view y, scene x, scene y].
    nlohmann::json inliers = nlohmann::json::array();
    for (size_t k = 0; k < d.inlierFeatures.size(); ++k) {
        cv::Point2f s = scene.points[size_t(d.inlierFeatures[k])], v = d.inlierViewPoints[k];
        inliers.push_back({v.x, v.y, s.x, s.y});
    }
    j["inlier_matches"] = inliers;
    return j;
}

void makeDrawFolder(const std::string& dir) {
    if (dir.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error(dir + ": cannot create the folder for --draw (" + ec.message() + ")");
}

std::unique_ptr<Recognizer> openRecognizer(const db::ObjectDatabase& database, const RecognitionParams& params) {
    auto recognizer = Recognizer::forDatabase(database, params);
    for (const std::string& note : recognizer->notes()) std::fprintf(stderr, "heft: %s\n", note.c_str());
    return recognizer;
}

}  // namespace heft::app
