#include "core/recog/comparison.h"

#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/recognizer.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace heft {

std::vector<TestFrame> loadTestSet(const std::string& path, const SiftParams& sift, const StereoParams& stereo,
                                   const std::function<void(size_t, size_t)>& progress) {
    db::ObjectDatabase testset(path, db::ObjectDatabase::Access::ReadOnly);
    std::vector<db::TestImage> images = testset.testImages(true);
    std::vector<TestFrame> frames;
    for (const auto& img : images) {
        if (img.labels.empty()) continue;  // unlabelled images cannot score anything
        frames.push_back(prepareTestFrame(img, sift, stereo));
        if (progress) progress(frames.size(), images.size());
    }
    if (frames.empty()) throw Error(path + " holds no labelled test images");
    return frames;
}

DatabaseScore scoreDatabase(const db::ObjectDatabase& database, const std::vector<TestFrame>& frames,
                            const RecognitionParams& params, bool curve, const std::function<void(size_t, size_t)>& step) {
    DatabaseScore out;
    out.path = database.path();
    std::vector<TaughtObject> objects;
    size_t most = 0;
    if (curve) {
        objects = database.taughtObjects();
        for (const auto& o : objects) most = std::max(most, o.snapshots.size());
    }
    Recognizer all(database.objectFeatures(), params);
    out.objects = all.objectNames().size(), out.features = all.featureCount();
    out.score = scoreTestSet(all, frames);
    if (step) step(1, 1 + most);
    if (!curve) return out;
    auto arm = database.armFeatures();
    for (size_t k = 1; k <= most; ++k) {
        Recognizer rec(featureSetOf(objects, int(k), arm ? arm->descriptors : cv::Mat()), params);
        out.bySnapshots.push_back(scoreTestSet(rec, frames));
        if (step) step(1 + k, 1 + most);
    }
    return out;
}

nlohmann::json scoreJson(const TestSetScore& s) {
    nlohmann::json per = nlohmann::json::array();
    for (const auto& o : s.perObject)
        per.push_back({{"object", o.object}, {"features", o.features}, {"matched_right", o.matchedRight},
                       {"matched_wrong", o.matchedWrong}, {"detected_fraction", o.features ? double(o.matchedRight) / o.features : 0.0},
                       {"images", o.images}, {"detected_in", o.detectedIn}});
    return {{"detected", s.detected.mean}, {"ci95", {s.detected.lo, s.detected.hi}},
            {"false", s.falseRate}, {"false_per_image", {{"mean", s.falsePerImage.mean}, {"ci95", {s.falsePerImage.lo, s.falsePerImage.hi}}}},
            {"detected_confirmed", s.detectedConfirmed.mean},
            {"detected_confirmed_ci95", {s.detectedConfirmed.lo, s.detectedConfirmed.hi}},
            {"false_confirmed", s.falseConfirmedRate},
            {"ratio_only", {{"detected", s.detectedRatioOnly.mean}, {"ci95", {s.detectedRatioOnly.lo, s.detectedRatioOnly.hi}},
                            {"false", s.falseRatioOnlyRate}}},
            {"images", s.detected.n}, {"object_features", s.objectFeatures}, {"background_features", s.backgroundFeatures},
            {"false_matches", s.falseMatches}, {"wrong_object_matches", s.wrongObject},
            {"false_detections", s.falseDetections}, {"false_on_arm", s.falseOnArm},
            {"false_near_object", s.falseNearObject}, {"per_object", per},
            {"confusion", {{"objects", s.confusionNames}, {"counts", s.confusion}}},
            {"recognition_ms_per_image", s.meanRecognition_ms}};
}

std::vector<std::string> testImagesTaughtFrom(const db::ObjectDatabase& database, const std::vector<db::TestImage>& images) {
    // Two decodes of one picture (JPEG in the database, PNG in the test set) differ by a few grey
    // levels; two frames of one scene with the object elsewhere differ a lot, but only in a few
    // percent of the pixels: so the share of pixels that differ clearly, not the mean difference.
    constexpr int kDiffers_grey = 24;
    constexpr double kSameImage_share = 0.002;
    std::vector<cv::Mat> taught;
    std::vector<cv::Size> taughtSize;
    // Only the images: reading the sessions would load every feature and descriptor too.
    for (const auto& [id, size] : database.snapshotsWithImages())
        taught.push_back(database.snapshotImage(id, cv::IMREAD_REDUCED_GRAYSCALE_2)), taughtSize.push_back(size);
    std::vector<std::string> out;
    if (taught.empty()) return out;
    for (const auto& image : images) {
        if (image.left.empty() || image.labels.empty()) continue;  // only the images that are scored
        cv::Mat grey, small;
        if (image.left.channels() == 3) cv::cvtColor(image.left, grey, cv::COLOR_BGR2GRAY);
        else grey = image.left;
        for (size_t k = 0; k < taught.size(); ++k) {
            if (taught[k].empty() || taughtSize[k] != image.left.size()) continue;
            if (small.size() != taught[k].size()) cv::resize(grey, small, taught[k].size(), 0, 0, cv::INTER_AREA);
            cv::Mat diff;
            cv::absdiff(small, taught[k], diff);
            if (cv::countNonZero(diff > kDiffers_grey) < kSameImage_share * double(diff.total())) {
                out.push_back(image.name);
                break;
            }
        }
    }
    return out;
}

nlohmann::json databaseScoreJson(const DatabaseScore& s) {
    nlohmann::json j = scoreJson(s.score);
    j["path"] = s.path;
    j["objects"] = s.objects;
    j["database_features"] = s.features;
    j["training_images_in_test_set"] = s.trainingImages;
    if (!s.bySnapshots.empty()) {
        nlohmann::json curve = nlohmann::json::array();
        for (size_t k = 0; k < s.bySnapshots.size(); ++k) {
            const auto& c = s.bySnapshots[k];
            curve.push_back({{"snapshots", k + 1}, {"detected", c.detected.mean}, {"ci95", {c.detected.lo, c.detected.hi}},
                             {"false", c.falseRate}});
        }
        j["by_snapshots"] = curve;
    }
    return j;
}

}  // namespace heft
