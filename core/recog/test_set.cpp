#include "core/recog/test_set.h"

#include "core/calibration.h"
#include "core/error.h"
#include "core/recog/stereo_scene.h"
#include "core/teach/descriptor.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

namespace heft {

std::string rectifiedCalibrationJson(double fx, double fy, double cx, double cy, double baseline_m) {
    return nlohmann::json{{"fx", fx}, {"fy", fy}, {"cx", cx}, {"cy", cy}, {"baseline_m", baseline_m}}.dump();
}

TestFrame prepareTestFrame(const db::TestImage& image, const SiftParams& sift, const StereoParams& stereo) {
    TestFrame f;
    f.name = image.name;
    f.scene.imageSize = image.left.size();
    if (!image.right.empty()) {
        auto j = nlohmann::json::parse(image.calibration, nullptr, false);
        if (!j.is_object() || !j.contains("fx") || !j.contains("baseline_m"))
            throw Error("test image '" + image.name + "' is a stereo pair without a rectified calibration");
        StereoCalibration calib = StereoCalibration::rectified(image.left.size(), j["fx"], j.value("fy", j["fx"].get<double>()),
                                                               j["cx"], j["cy"], j["baseline_m"]);
        StereoFeatureSet set = StereoFeatureExtractor(sift, stereo, calib).process(image.left, image.right);
        f.scene = stereoScene(set, calib.fx(), image.left.size());
    } else {
        f.scene = imageScene(SiftExtractor(sift).extract(image.left), image.left.size());
    }
    cv::Mat distance;  // to the nearest object pixel
    if (!image.labels.empty()) {
        cv::Mat notObject = image.labels < 2;
        cv::distanceTransform(notObject, distance, cv::DIST_L2, 3);
    }
    for (auto p : f.scene.points) {
        std::string object;
        bool arm = false;
        float d = INFINITY;
        if (!image.labels.empty()) {
            int v = image.labels.at<uint8_t>(cv::Point(std::clamp(int(std::lround(p.x)), 0, image.labels.cols - 1),
                                                       std::clamp(int(std::lround(p.y)), 0, image.labels.rows - 1)));
            auto it = image.classes.find(v);
            if (it != image.classes.end() && it->second.kind == "object") object = it->second.object;
            arm = it != image.classes.end() && it->second.kind == "arm";
            d = distance.at<float>(cv::Point(std::clamp(int(std::lround(p.x)), 0, distance.cols - 1),
                                             std::clamp(int(std::lround(p.y)), 0, distance.rows - 1)));
        }
        f.truthObject.push_back(object);
        f.onArm.push_back(arm);
        f.objectDistance_px.push_back(d);
    }
    return f;
}

MeanCi meanCi(const std::vector<double>& v) {
    MeanCi m;
    m.n = int(v.size());
    if (v.empty()) return m;
    double sum = 0;
    for (double x : v) sum += x;
    m.mean = sum / double(v.size());
    double var = 0;
    for (double x : v) var += (x - m.mean) * (x - m.mean);
    double se = v.size() > 1 ? std::sqrt(var / double(v.size() - 1) / double(v.size())) : 0.0;
    m.lo = m.mean - 1.96 * se, m.hi = m.mean + 1.96 * se;
    return m;
}

TestSetScore scoreTestSet(const Recognizer& recognizer, const std::vector<TestFrame>& frames,
                          std::vector<FrameScore>* perFrame) {
    TestSetScore out;
    const auto& names = recognizer.objectNames();
    std::map<std::string, ObjectScore> per;
    std::set<std::string> allNames(names.begin(), names.end());
    for (const auto& f : frames)
        for (const auto& t : f.truthObject)
            if (!t.empty()) allNames.insert(t);
    out.confusionNames.assign(allNames.begin(), allNames.end());
    std::map<std::string, int> nameIndex;
    for (size_t i = 0; i < out.confusionNames.size(); ++i) nameIndex[out.confusionNames[i]] = int(i);
    out.confusion.assign(out.confusionNames.size(), std::vector<int>(out.confusionNames.size(), 0));
    std::vector<double> detected, confirmed, ratioOnly, falses;
    double totalMs = 0;
    if (perFrame) perFrame->clear();
    for (const auto& f : frames) {
        Recognition r = recognizer.recognize(f.scene);
        totalMs += r.match_ms + r.geometry_ms;
        int objectFeatures = 0, right = 0, rightConfirmed = 0, rightRatio = 0, background = 0, falseMatches = 0;
        std::set<std::string> present;
        for (size_t i = 0; i < f.truthObject.size(); ++i) {
            const std::string& truth = f.truthObject[i];
            int m = r.recognizedObject[i], c = r.confirmedObject[i], ratio = r.matchedObject[i];
            if (truth.empty()) {
                ++background;
                if (c >= 0) ++out.falseConfirmed;
                if (ratio >= 0) ++out.falseRatioOnly;
                if (m >= 0) {
                    ++falseMatches;
                    if (f.onArm[i]) ++out.falseOnArm;
                    if (f.objectDistance_px[i] <= TestSetScore::kNearObject_px) ++out.falseNearObject;
                }
                continue;
            }
            present.insert(truth);
            ++objectFeatures;
            ObjectScore& o = per[truth];
            o.object = truth;
            ++o.features;
            if (m >= 0 && names[size_t(m)] == truth) ++right, ++o.matchedRight;
            else if (m >= 0) ++o.matchedWrong, ++out.wrongObject;
            if (c >= 0 && names[size_t(c)] == truth) ++rightConfirmed;
            if (ratio >= 0 && names[size_t(ratio)] == truth) ++rightRatio;
        }
        std::set<std::string> found;
        for (const auto& d : r.detections) found.insert(d.object);
        for (const auto& t : present) {
            ObjectScore& o = per[t];
            ++o.images;
            if (found.count(t)) ++o.detectedIn;
            for (const auto& d : found) ++out.confusion[size_t(nameIndex[t])][size_t(nameIndex[d])];
        }
        for (const auto& d : found)
            if (!present.count(d)) ++out.falseDetections;
        if (perFrame) perFrame->push_back({objectFeatures, right, background, falseMatches, std::move(r)});
        out.objectFeatures += objectFeatures, out.backgroundFeatures += background, out.falseMatches += falseMatches;
        if (objectFeatures > 0) {
            detected.push_back(double(right) / objectFeatures);
            confirmed.push_back(double(rightConfirmed) / objectFeatures);
            ratioOnly.push_back(double(rightRatio) / objectFeatures);
        }
        if (background > 0) falses.push_back(double(falseMatches) / background);
    }
    out.detected = meanCi(detected);
    out.detectedConfirmed = meanCi(confirmed);
    out.detectedRatioOnly = meanCi(ratioOnly);
    out.falseRatioOnlyRate = out.backgroundFeatures ? double(out.falseRatioOnly) / out.backgroundFeatures : 0.0;
    out.falsePerImage = meanCi(falses);
    out.falseRate = out.backgroundFeatures ? double(out.falseMatches) / out.backgroundFeatures : 0.0;
    out.falseConfirmedRate = out.backgroundFeatures ? double(out.falseConfirmed) / out.backgroundFeatures : 0.0;
    for (auto& [n, o] : per) out.perObject.push_back(o);
    out.meanRecognition_ms = frames.empty() ? 0 : totalMs / double(frames.size());
    return out;
}

db::ObjectFeatureSet featureSetOf(const std::vector<TaughtObject>& objects, int maxSnapshots, const cv::Mat& negatives) {
    db::ObjectFeatureSet set;
    set.negatives = negatives;
    std::vector<cv::Mat> rows;
    for (size_t o = 0; o < objects.size(); ++o) {
        set.objectNames.push_back(objects[o].name);
        size_t n = objects[o].snapshots.size();
        if (maxSnapshots > 0) n = std::min(n, size_t(maxSnapshots));
        const auto& starts = objects[o].graspStarts;
        for (size_t s = 0; s < n; ++s) {
            const Snapshot& snap = objects[o].snapshots[s];
            // Snapshot numbers start again with each grasp's session: the index keeps views apart.
            int64_t view = snap.id ? snap.id : int64_t(o) * 100000 + int64_t(s) + 1;
            const int64_t grasp = std::upper_bound(starts.begin(), starts.end(), s) - starts.begin();
            if (snap.cameraFromGripper) set.cameraFromGripperOf.emplace(view, *snap.cameraFromGripper);
            if (!starts.empty()) set.graspOf.emplace(view, grasp);
            for (size_t i = 0; i < snap.features.size(); ++i) {
                const SnapshotFeature& f = snap.features[i];
                if (f.label != FeatureLabel::Object) continue;
                set.objectOf.push_back(int(o));
                set.snapshotOf.push_back(view);
                // Each grasp's session numbers its trajectories afresh.
                set.pointOf.push_back(int64_t(o) << 32 ^ grasp << 48 ^ f.trajectoryId);
                set.keypoints.push_back(f.feature.left.pt);
                set.sizes_px.push_back(f.feature.left.size);
                set.positions_m.push_back(f.feature.position_m.cast<float>());
                set.imageSizeOf.push_back(snap.imageSize);
                rows.push_back(snap.descriptors.row(int(i)));
            }
        }
    }
    if (!rows.empty()) cv::vconcat(rows, set.descriptors);
    else set.descriptors = cv::Mat(0, kSiftDescriptorSize, CV_32F);
    return set;
}

}  // namespace heft
