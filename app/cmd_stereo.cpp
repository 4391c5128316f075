// stereo-match, stereo-eval, stereo-thresholds, track-thresholds: Algorithm 1 on a pair, over a
// recording, and the paper's threshold studies (Figure 3 for stereo pairs, Figure 4 for tracking).
#include "app/command_args.h"
#include "app/commands.h"
#include "core/io/image_file.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/eval/scorer.h"
#include "core/eval/statistics.h"
#include "core/eval/track_drift.h"
#include "hw/recording.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>

namespace heft::app {

namespace {

cv::Mat readImage(const std::string& path, const char* which) {
    cv::Mat img = readImageFile(path, cv::IMREAD_COLOR);
    if (img.empty()) throw Error(path + ": cannot read the " + std::string(which) + " image (missing or not an image)");
    return img;
}

nlohmann::json scoreJson(const eval::StereoScore& s) {
    return {{"features", s.features},
            {"scored", s.scored},
            {"incorrect", s.incorrect},
            {"incorrect_rate", s.incorrectRate()},
            {"mean_relative_depth_error", s.meanRelativeDepthError()},
            {"mean_depth_error_m", s.meanDepthError_m()}};
}

// Percentage of pairs with a value below each threshold: the curves of the paper's Figure 3.
nlohmann::json cumulative(const std::vector<float>& v, double step, double max) {
    nlohmann::json rows = nlohmann::json::array();
    for (auto [threshold, percent] : eval::cumulativePercent(v, step, max))
        rows.push_back({{"threshold", threshold}, {"percent", percent}});
    return rows;
}

using eval::describe;
using eval::Distribution;
using eval::fractionWithin;
using eval::percentile;
using eval::robustSpread;

}  // namespace

int runStereoMatch(int argc, char** argv) {
    Args args = argsFor("stereo-match", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string leftPath = args.require("left"), rightPath = args.require("right");
    std::string calibPath = args.require("calib"), jsonPath = args.require("json");
    cv::Mat left = readImage(leftPath, "left"), right = readImage(rightPath, "right");
    if (left.size() != right.size())
        throw Error(rightPath + ": size " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                    " differs from the left image's " + std::to_string(left.cols) + "x" + std::to_string(left.rows));
    StereoCalibration calib = StereoCalibration::load(calibPath, left.size());
    if (calib.imageSize() != left.size())
        throw Error(calibPath + ": calibrated for " + std::to_string(calib.imageSize().width) + "x" +
                    std::to_string(calib.imageSize().height) + " images, but " + leftPath + " is " +
                    std::to_string(left.cols) + "x" + std::to_string(left.rows));
    cv::Mat l, r;
    calib.rectify(left, right, l, r);
    auto t0 = std::chrono::steady_clock::now();
    StereoFeatureExtractor extractor(settings.sift, settings.stereo, calib);
    StereoFeatureSet set = extractor.process(l, r);
    double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    nlohmann::json doc;
    doc["count"] = set.features.size();
    doc["mode"] = settings.stereo.mode;
    doc["left_features"] = set.leftCount;
    doc["right_features"] = set.rightCount;
    doc["calibration"] = {{"origin", calib.origin()}, {"fx", calib.fx()}, {"baseline_m", calib.baseline_m()},
                          {"rectified_on_load", calib.needsRemap()}};
    nlohmann::json features = nlohmann::json::array();
    for (const auto& f : set.features) features.push_back(featureJson(f));
    doc["features"] = std::move(features);
    doc["timings_ms"] = {{"sift_left", set.siftLeft_ms}, {"sift_right", set.siftRight_ms},
                         {"sift_pair", set.sift_ms}, {"match", set.match_ms}, {"total", total}};
    if (args.has("gt-disparity")) {
        std::string gtPath = args.get("gt-disparity", "");
        cv::Mat disp = readImageFile(gtPath, cv::IMREAD_UNCHANGED);
        if (disp.empty() || disp.type() != CV_32FC1)
            throw Error(gtPath + ": not a single-channel float disparity image (PFM)");
        if (disp.size() != left.size()) throw Error(gtPath + ": size differs from " + leftPath);
        double tol = args.getDouble("tolerance", 2, 0.01, 1000, "px");
        auto score = eval::Scorer::scoreStereo(set, disp, calib, tol);
        doc["evaluation"] = scoreJson(score);
        doc["evaluation"]["tolerance_px"] = tol;
        std::cout << set.features.size() << " stereo features, " << score.incorrect << " of " << score.scored
                  << " scored incorrect (" << 100.0 * score.incorrectRate() << "%)\n";
    } else {
        std::cout << set.features.size() << " stereo features (" << set.leftCount << " left, " << set.rightCount
                  << " right SIFT features)\n";
    }
    writeJson(doc, jsonPath);
    return 0;
}

int runStereoEval(int argc, char** argv) {
    Args args = argsFor("stereo-eval", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string dir = args.require("recording"), jsonPath = args.require("json");
    int maxFrames = args.getInt("frames", 0);
    double tol = args.getDouble("tolerance", 2, 0.01, 1000, "px");
    std::optional<AtomicTextFile> incorrectCsv;  // written whole at the end; the path is checked now
    if (args.has("incorrect-csv")) {
        incorrectCsv.emplace(args.get("incorrect-csv", ""));
        incorrectCsv->stream() << "frame,xl,yl,xr,disparity,surface_class,surface\n";
    }
    hw::RecordingSource rec(dir);
    if (!rec.hasGroundTruth()) throw Error(dir + ": the recording has no ground truth (gt/surfaces.csv)");
    StereoFeatureExtractor extractor(settings.sift, settings.stereo, rec.calibration());
    eval::StereoScore total;
    std::map<std::string, std::pair<size_t, size_t>> byClass;  // surface class -> (scored, incorrect)
    size_t edgeScored = 0, edgeIncorrect = 0;  // features within 2 px of a depth discontinuity
    nlohmann::json perFrame = nlohmann::json::array();
    size_t frames = 0;
    double siftMs = 0, matchMs = 0;
    while (auto frame = rec.next()) {
        StereoFeatureSet set = extractor.process(frame->left, frame->right);
        auto s = eval::Scorer::scoreStereo(set, *rec.groundTruth(), rec.calibration(), tol);
        total.add(s);
        auto verdicts = eval::Scorer::classifyStereo(set, *rec.groundTruth(), rec.calibration(), tol);
        for (size_t k = 0; k < verdicts.size(); ++k) {
            if (verdicts[k] < 0) continue;
            uint16_t id = eval::Scorer::surfaceAt(*rec.groundTruth(), set.features[k].left.pt);
            std::string cls = "unknown";
            for (const auto& sf : *rec.surfaces())
                if (sf.id == id) cls = surfaceClassName(sf.cls);
            auto& c = byClass[cls];
            c.first += 1;
            c.second += verdicts[k];
            if (eval::Scorer::nearDepthEdge(*rec.groundTruth(), set.features[k].left.pt)) {
                ++edgeScored;
                edgeIncorrect += verdicts[k];
            }
            if (verdicts[k] == 1 && incorrectCsv) {
                const auto& f = set.features[k];
                incorrectCsv->stream() << frame->index << ',' << f.left.pt.x << ',' << f.left.pt.y << ',' << f.xRight << ','
                             << f.disparity() << ',' << cls << ',' << id << '\n';
            }
        }
        siftMs += set.sift_ms;
        matchMs += set.match_ms;
        perFrame.push_back({{"index", frame->index}, {"features", s.features}, {"incorrect", s.incorrect},
                            {"incorrect_rate", s.incorrectRate()}});
        ++frames;
        progress("stereo-eval: frame " + std::to_string(frames) + "/" + std::to_string(rec.frameCount()) + ", " +
                 std::to_string(s.features) + " features");
        if (maxFrames > 0 && int(frames) >= maxFrames) break;
    }
    progressDone();
    nlohmann::json doc = scoreJson(total);
    doc["frames"] = frames;
    doc["mode"] = settings.stereo.mode;
    doc["features_per_frame"] = frames ? double(total.features) / double(frames) : 0.0;
    doc["incorrect_rate"] = total.incorrectRate();
    doc["tolerance_px"] = tol;
    doc["timings_ms"] = {{"sift_pair_mean", frames ? siftMs / frames : 0}, {"match_mean", frames ? matchMs / frames : 0}};
    doc["per_frame"] = std::move(perFrame);
    doc["at_depth_edges"] = {{"scored", edgeScored}, {"incorrect", edgeIncorrect}};
    doc["away_from_depth_edges"] = {
        {"scored", total.scored - edgeScored},
        {"incorrect", total.incorrect - edgeIncorrect},
        {"incorrect_rate", total.scored > edgeScored ? double(total.incorrect - edgeIncorrect) / double(total.scored - edgeScored) : 0.0}};
    for (const auto& [cls, c] : byClass)
        doc["by_surface_class"][cls] = {{"scored", c.first}, {"incorrect", c.second},
                                        {"incorrect_rate", c.first ? double(c.second) / double(c.first) : 0.0}};
    if (incorrectCsv) incorrectCsv->commit();
    writeJson(doc, jsonPath);
    std::cout << frames << " frames, " << doc["features_per_frame"].get<double>() << " features per frame, incorrect rate "
              << 100.0 * total.incorrectRate() << "%, mean depth error of correct features "
              << 100.0 * total.meanRelativeDepthError() << "% of depth\n";
    return 0;
}

int runStereoThresholds(int argc, char** argv) {
    Args args = argsFor("stereo-thresholds", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string dir = args.require("recording"), jsonPath = args.require("json");
    int maxFrames = args.getInt("frames", 0);
    hw::RecordingSource rec(dir);
    if (!rec.hasGroundTruth()) throw Error(dir + ": the recording has no ground truth (gt/surfaces.csv)");
    SiftExtractor sift(settings.sift);
    eval::ThresholdSamples samples;
    int frames = 0;
    while (auto frame = rec.next()) {
        ImageFeatures l, r;
        sift.extractPair(frame->left, frame->right, l, r);
        eval::Scorer::sampleThresholds(l, r, *rec.groundTruth(), rec.calibration(), unsigned(frame->index), samples);
        ++frames;
        progress("stereo-thresholds: frame " + std::to_string(frames) + "/" + std::to_string(rec.frameCount()));
        if (maxFrames > 0 && frames >= maxFrames) break;
    }
    progressDone();
    Distribution ori = describe(samples.correspondingOrientation), desc = describe(samples.correspondingDescriptor);
    Distribution rnd = describe(samples.randomDescriptor);
    nlohmann::json doc;
    doc["frames"] = frames;
    doc["corresponding_pairs"] = ori.n;
    doc["random_pairs"] = rnd.n;
    doc["orientation"] = {{"mean_deg", ori.mean}, {"sd_deg", ori.sd},
                          {"median_deg", percentile(samples.correspondingOrientation, 0.5)},
                          {"p90_deg", percentile(samples.correspondingOrientation, 0.9)},
                          {"fraction_within_paper_threshold", fractionWithin(samples.correspondingOrientation, 13.f)},
                          {"suggested_threshold_deg", ori.mean + 3 * ori.sd}, {"paper_threshold_deg", 13.0}};
    doc["descriptor"] = {{"corresponding_mean", desc.mean},
                         {"fraction_within_paper_threshold", fractionWithin(samples.correspondingDescriptor, 300.f)},
                         {"corresponding_sd", desc.sd},
                         {"random_mean", rnd.mean},
                         {"random_sd", rnd.sd},
                         {"suggested_threshold_90pct", percentile(samples.correspondingDescriptor, 0.9)},
                         {"paper_threshold", 300.0}};
    doc["figure3"] = {{"corresponding", cumulative(samples.correspondingDescriptor, 25, 700)},
                      {"non_corresponding", cumulative(samples.randomDescriptor, 25, 700)}};
    writeJson(doc, jsonPath);
    std::cout << ori.n << " corresponding pairs: orientation difference " << ori.mean << " +- " << ori.sd
              << " deg (threshold mean+3sd = " << ori.mean + 3 * ori.sd << "), 90% of descriptor distances below "
              << percentile(samples.correspondingDescriptor, 0.9) << "; random pairs " << rnd.mean << " +- " << rnd.sd
              << '\n';
    return 0;
}

namespace {

// Figure 4's rows: the held object's descriptor distances and orientation differences per gap.
// OpenCV gives one location several orientations: where a point's twin of the same orientation was
// not detected, the pair found is a sibling of another orientation, hundreds of units away. Those
// outliers swamp a plain mean + 3 sd, so the spread is the robust one.
nlohmann::json driftPerGap(const eval::TrackDrift& drift) {
    nlohmann::json perGap = nlohmann::json::array();
    for (int k = 1; k <= drift.maxGap(); ++k) {
        const auto& dv = drift.descriptorDistances()[size_t(k - 1)];
        const auto& ov = drift.orientationDifferences()[size_t(k - 1)];
        Distribution d = describe(dv), o = describe(ov);
        auto [dMed, dSd] = robustSpread(dv);
        auto [oMed, oSd] = robustSpread(ov);
        perGap.push_back({{"gap_frames", k}, {"pairs", d.n}, {"descriptor_mean", d.mean}, {"descriptor_sd", d.sd},
                          {"descriptor_median", dMed}, {"descriptor_robust_sd", dSd},
                          {"descriptor_p90", percentile(dv, 0.9)}, {"descriptor_p95", percentile(dv, 0.95)}, {"orientation_mean_deg", o.mean},
                          {"orientation_sd_deg", o.sd}, {"orientation_median_deg", oMed},
                          {"orientation_robust_sd_deg", oSd}, {"orientation_p90_deg", percentile(ov, 0.9)},
                          {"orientation_p95_deg", percentile(ov, 0.95)}});
    }
    return perGap;
}

}  // namespace

int runTrackThresholds(int argc, char** argv) {
    Args args = argsFor("track-thresholds", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::string dir = args.require("recording"), jsonPath = args.require("json");
    int maxFrames = args.getInt("frames", 0), maxGap = args.getInt("max-gap", 30), gap = args.getInt("gap", 3);
    if (maxGap < 1) throw Error("--max-gap must be at least 1 frame");
    if (gap < 1 || gap > maxGap) throw Error("--gap must be between 1 and --max-gap (" + std::to_string(maxGap) + ")");
    hw::RecordingSource rec(dir);
    if (!rec.hasGroundTruth()) throw Error(dir + ": the recording has no ground truth (gt/surfaces.csv)");
    const hw::RecordingMeta& meta = rec.meta();
    StereoFeatureExtractor extractor(settings.sift, settings.stereo, rec.calibration());
    eval::TrackDrift drift(maxGap);
    int frames = 0, withArm = 0;
    while (auto frame = rec.next()) {
        if (frame->arm) {
            ++withArm;
            Eigen::Vector3d gripper_c = meta.R_cw * frame->arm->position_m + meta.t_cw;
            drift.addFrame(extractor.process(frame->left, frame->right), *rec.groundTruth(), *rec.surfaces(),
                           rec.calibration(), gripper_c);
        }
        ++frames;
        progress("track-thresholds: frame " + std::to_string(frames) + "/" + std::to_string(rec.frameCount()));
        if (maxFrames > 0 && frames >= maxFrames) break;
    }
    progressDone();
    if (withArm == 0) throw Error(dir + ": no frame reports the arm's position (frames.csv arm_x..); the study follows the held object");
    if (drift.heldFeatures() == 0)
        throw Error(dir + ": no stereo feature lies on a held object; record a session with an object (sim.object)");
    const auto& dAt = drift.descriptorDistances()[size_t(gap - 1)];
    const auto& oAt = drift.orientationDifferences()[size_t(gap - 1)];
    auto [dMed, dSd] = robustSpread(dAt);
    auto [oMed, oSd] = robustSpread(oAt);
    double dSuggest = dMed + 3 * dSd, oSuggest = oMed + 3 * oSd;
    size_t pairs = dAt.size();
    const TrackerParams& tp = settings.tracker;
    // A link must pass both gates; the samples of one gap are pairs, index by index.
    size_t both = 0;
    for (size_t i = 0; i < dAt.size(); ++i)
        both += dAt[i] <= tp.descriptor_threshold && oAt[i] <= tp.orientation_threshold_deg;
    nlohmann::json doc;
    doc["recording"] = dir;
    doc["frames"] = frames;
    doc["frame_rate_hz"] = rec.frameRate_hz();
    doc["arm_speed_mps"] = meta.armSpeed_mps;
    doc["held_features"] = drift.heldFeatures();
    doc["figure4"] = driftPerGap(drift);
    doc["gap_frames"] = gap;
    doc["suggested"] = {{"descriptor_threshold", dSuggest}, {"orientation_threshold_deg", oSuggest},
                        {"fraction_within_descriptor", fractionWithin(dAt, dSuggest)},
                        {"fraction_within_orientation", fractionWithin(oAt, oSuggest)},
                        {"rule", "median + 3 robust sd at the gap (the paper's mean + 3 sd 'after 3 frames')"}};
    doc["current"] = {{"descriptor_threshold", tp.descriptor_threshold},
                      {"orientation_threshold_deg", tp.orientation_threshold_deg},
                      {"fraction_within_descriptor", fractionWithin(dAt, tp.descriptor_threshold)},
                      {"fraction_within_orientation", fractionWithin(oAt, tp.orientation_threshold_deg)},
                      {"fraction_within_both", pairs ? double(both) / double(pairs) : 0.0}};
    doc["paper"] = {{"descriptor_mean", 100.0}, {"descriptor_sd", 50.0}, {"orientation_mean_deg", 1.3},
                    {"orientation_sd_deg", 1.2}, {"descriptor_threshold", 250.0}, {"orientation_threshold_deg", 5.0}};
    writeJson(doc, jsonPath);
    std::cout << pairs << " pairs " << gap << " frames apart on the held object: descriptor " << dMed << " +- " << dSd
              << " (threshold " << dSuggest << "), orientation " << oMed << " +- " << oSd << " deg (threshold " << oSuggest
              << " deg; median +- robust sd); paper 100 +- 50 and 1.3 +- 1.2 deg: 250 and 5 deg\n";
    return 0;
}

}  // namespace heft::app
