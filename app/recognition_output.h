#pragma once
// What `heft recognize` and `heft recognize-eval` share: reading an image, its scene features at
// the working resolution, and a detection as JSON (homography, outline, inliers in original pixels).
#include "core/recog/recognizer.h"
#include "core/sift_features.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>

namespace heft::app {

cv::Mat readImage(const std::string& path, int flags);  // throws heft::Error naming the file
// A photo to learn or recognise: as readImage in colour, and refused when it is too thin for the
// recognizer's working copies (under 16 px a side, or more than 32 times as long as wide).
cv::Mat readPhoto(const std::string& path);
// With region parameters (Recognizer::layoutQuads), also the photo's candidate regions for the
// layout check (core/recog/layout.h), the time finding them took in regions_ms.
SceneFeatures imageSceneOf(const cv::Mat& image, const SiftParams& sift, const std::optional<QuadParams>& regions,
                           double* regions_ms = nullptr);
nlohmann::json detectionJson(const Detection& d, const SceneFeatures& scene);
nlohmann::json outlineJson(const std::vector<cv::Point2f>& outline);
// The database's recognizer (Recognizer::forDatabase), what could not be used beside the database
// said on stderr.
std::unique_ptr<Recognizer> openRecognizer(const db::ObjectDatabase& database, const RecognitionParams& params);
// Creates the folder --draw names (nothing when empty); throws heft::Error naming it.
void makeDrawFolder(const std::string& dir);

}  // namespace heft::app
