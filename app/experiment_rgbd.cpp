#include "app/experiment_rgbd.h"

#include "app/common.h"
#include "app/json_file.h"
#include "core/error.h"
#include "core/rgbd/rgbd_classifier.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <map>

namespace heft::app {

RgbdFrame rgbdFrameOf(const hw::sim::RgbdCapture& c) { return c.frame(); }

int truthOfSegment(const hw::sim::RgbdCapture& c, const Extraction& e, int cluster) {
    std::map<int, int> votes;
    int total = 0;
    for (size_t i = 0; i < e.labels.size(); ++i)
        if (int(e.labels[i]) == cluster) {
            ++total;
            ++votes[c.pointObject[i]];
        }
    for (const auto& [object, n] : votes)
        if (object > 0 && 2 * n >= total) return object - 1;
    return -1;
}

namespace {

struct Scene {
    hw::sim::RgbdCapture capture;
    RgbdFrame frame;
    RgbdSegmentation seg;         // masks once; views per orientation scheme
    std::vector<int> truth;       // per segment
    std::map<int, int> visible;   // object -> depth points seen (objects present)
};

constexpr int kMinVisiblePoints = 300;  // an object less visible than this is not counted

}  // namespace

namespace {

const RgbdFeature kFeatures[] = {RgbdFeature::Gray, RgbdFeature::CyColor, RgbdFeature::Fused};

// A capture, its extraction and its masks once; the features of each orientation scheme are
// computed on the same masks.
Scene prepareScene(hw::sim::RgbdSimulator& sim, const hw::Settings& settings,
                   const std::vector<hw::sim::PlacedObject>& placed, unsigned seed) {
    Scene sc;
    sc.capture = sim.capture(placed, seed);
    sc.frame = sc.capture.frame();
    sc.seg = maskObjects(sc.frame, settings.extract);
    for (const auto& seg : sc.seg.segments) sc.truth.push_back(truthOfSegment(sc.capture, sc.seg.extraction, seg.cluster.id));
    for (uint16_t o : sc.capture.pointObject)
        if (o > 0) ++sc.visible[o - 1];
    return sc;
}

// One orientation scheme: the classifier learned from one view of each object, and how each
// feature recognises the objects of the test scenes.
struct OrientationScore {
    double train_s = 0;
    int present = 0, segmentedPresent = 0, trainingFailures = 0;
    std::map<RgbdFeature, int> correct;
    // confusion[f][truth][given]; column nObjects: present but not segmented.
    std::map<RgbdFeature, std::vector<std::vector<int>>> confusion;
};

// The test scenes' objects recognised with `classifier`, into `score`.
void classifyScenes(std::vector<Scene>& tests, const RgbdClassifier& classifier, const RgbdFeatureParams& fp,
                    int nObjects, OrientationScore& score) {
    for (RgbdFeature f : kFeatures) score.confusion[f].assign(size_t(nObjects), std::vector<int>(size_t(nObjects) + 1, 0));
    for (auto& sc : tests) {
        describeObjects(sc.frame, sc.seg, fp);
        const auto& segs = sc.seg.segments;
        std::map<int, int> segmentOf;  // object -> its largest segment
        for (size_t i = 0; i < segs.size(); ++i) {
            int o = sc.truth[i];
            if (o < 0 || !segs[i].problem.empty()) continue;
            if (!segmentOf.count(o) || segs[i].cluster.points > segs[size_t(segmentOf[o])].cluster.points) segmentOf[o] = int(i);
        }
        for (const auto& [o, n] : sc.visible) {
            if (n < kMinVisiblePoints) continue;
            ++score.present;
            auto it = segmentOf.find(o);
            if (it == segmentOf.end()) {
                for (auto& [f, c] : score.confusion) ++c[size_t(o)][size_t(nObjects)];
                continue;  // not segmented: counts as not recognised
            }
            ++score.segmentedPresent;
            const ObjectView& v = segs[size_t(it->second)].view;
            for (RgbdFeature f : kFeatures) {
                int given = classifier.classify(v, f).object;
                if (given == o) ++score.correct[f];
                if (given >= 0) ++score.confusion[f][size_t(o)][size_t(given)];
            }
        }
    }
}

OrientationScore scoreOrientation(const char* orientation, std::vector<Scene>& training, std::vector<Scene>& tests,
                                  const hw::sim::RgbdSimulator& sim, const hw::Settings& settings) {
    using Clock = std::chrono::steady_clock;
    const int nObjects = int(training.size());
    RgbdFeatureParams fp = settings.rgbd;
    fp.orientation = orientation;
    RgbdClassifier classifier(fp);
    OrientationScore score;
    auto tt = Clock::now();
    for (int m = 0; m < nObjects; ++m) {
        Scene& sc = training[size_t(m)];
        describeObjects(sc.frame, sc.seg, fp);
        // Self-supervised: the training view's largest cluster is the object.
        int best = largestSegment(sc.seg);
        if (best < 0) ++score.trainingFailures;
        classifier.addView(sim.objects()[size_t(m)].name, best < 0 ? ObjectView{} : sc.seg.segments[size_t(best)].view);
    }
    classifier.build();
    score.train_s = std::chrono::duration<double>(Clock::now() - tt).count();
    classifyScenes(tests, classifier, fp, nObjects, score);
    return score;
}

}  // namespace

int runRgbdExperiment(const Args& args, hw::Settings& settings) {
    using Clock = std::chrono::steady_clock;
    int nObjects = args.getInt("objects", 18), nScenes = args.getInt("scenes", 42);
    if (nObjects < 2) throw Error("--objects must be at least 2");
    if (nScenes < 1) throw Error("--scenes must be at least 1");
    unsigned seed = unsigned(settings.sim.seed);
    std::string jsonPath = args.require("json");
    settings.rgbdSim.objects = nObjects;
    hw::sim::RgbdSimulator sim(settings.rgbdSim, seed);
    auto t0 = Clock::now();
    std::vector<Scene> training, tests;
    for (int m = 0; m < nObjects; ++m) {
        training.push_back(prepareScene(sim, settings, sim.trainingScene(m, seed * 7919u + unsigned(m)), seed * 31u + unsigned(m)));
        progress("experiment rgbd: training view " + std::to_string(m + 1) + "/" + std::to_string(nObjects));
    }
    std::mt19937 rng(seed + 4242);
    std::uniform_int_distribution<int> count(3, std::min(7, nObjects));
    for (int s = 0; s < nScenes; ++s) {
        tests.push_back(prepareScene(sim, settings, sim.clutteredScene(count(rng), seed * 104729u + unsigned(s)),
                                     seed * 131u + unsigned(s) + 1000));
        progress("experiment rgbd: scene " + std::to_string(s + 1) + "/" + std::to_string(nScenes));
    }
    double prepare_s = std::chrono::duration<double>(Clock::now() - t0).count();

    nlohmann::json rows = nlohmann::json::array();
    OrientationScore last;
    int trainingFailures = 0;
    for (const char* orientation : {"radial", "local"}) {
        OrientationScore score = scoreOrientation(orientation, training, tests, sim, settings);
        trainingFailures += score.trainingFailures;
        for (RgbdFeature f : kFeatures) {
            double rate = score.present ? double(score.correct[f]) / score.present : 0;
            rows.push_back({{"orientation", orientation},
                            {"feature", rgbdFeatureName(f)},
                            {"recognition_rate", rate},
                            {"correct", score.correct[f]},
                            {"objects", score.present},
                            {"training_s", score.train_s},
                            {"confusion", score.confusion[f]}});
            std::printf("  %-7s %-8s recognition rate %.3f (%d of %d objects in %d scenes)\n", orientation,
                        rgbdFeatureName(f), rate, score.correct[f], score.present, nScenes);
        }
        last = std::move(score);
    }
    progressDone();
    const int present = last.present, segmentedPresent = last.segmentedPresent;
    nlohmann::json doc = {{"objects", nObjects},
                          {"scenes", nScenes},
                          {"seed", seed},
                          {"objects_in_scenes", present},
                          {"objects_segmented", segmentedPresent},
                          {"training_views_without_object", trainingFailures / 2},
                          {"segmentation_rate", present ? double(segmentedPresent) / present : 0},
                          {"rows", rows},
                          {"paper", {{"fused_radial_recognition_rate", 0.79}}},
                          {"prepare_s", prepare_s}};
    writeJson(doc, jsonPath);
    std::printf("experiment rgbd: %d objects, one training view each, %d scenes (%d objects in them, %d segmented); "
                "paper: Fused + Radial 0.79\n",
                nObjects, nScenes, present, segmentedPresent);
    return 0;
}

namespace {

// One of the artificial shapes, drawn as a camera would see it, with its object mask and the
// keypoints along its outline.
struct ShapeImage {
    cv::Mat image, mask;
    std::vector<cv::KeyPoint> keypoints;
};

// Large shapes, small keypoints: each descriptor sees a nearly straight piece of outline (a SIFT
// descriptor of a pure edge is very sensitive to its curvature).
ShapeImage drawShape(const std::string& n) {
    const int S = 1000, F = 5;  // canvas, and shape coordinates in units of S / 200
    // Drawn 4x larger and reduced: smooth, anti-aliased outlines (jagged ones would be texture).
    const int K = 2;
    cv::Mat big = cv::Mat::zeros(S * K, S * K, CV_8UC1);
    cv::Point c(S * K / 2, S * K / 2);
    const int U = F * K / 2;  // pixels of `big` per unit of the 400-unit layout
    if (n == "circle") cv::circle(big, c, 120 * U, 255, cv::FILLED);
    if (n == "donut") cv::circle(big, c, 120 * U, 255, cv::FILLED), cv::circle(big, c, 55 * U, 0, cv::FILLED);
    if (n == "square") cv::rectangle(big, cv::Rect(80 * U, 80 * U, 240 * U, 240 * U), 255, cv::FILLED);
    if (n == "rectangle") cv::rectangle(big, cv::Rect(40 * U, 120 * U, 320 * U, 160 * U), 255, cv::FILLED);
    if (n == "arbitrary") {
        std::vector<cv::Point> p = {{90, 80}, {300, 60}, {330, 200}, {250, 230}, {310, 330}, {120, 320}, {160, 200}};
        for (auto& q : p) q *= U;
        cv::fillPoly(big, std::vector<std::vector<cv::Point>>{p}, 255);
    }
    cv::Mat cover, shape;
    // Turned off the pixel grid (an axis-aligned edge is a degenerate SIFT input), reduced.
    cv::warpAffine(big, big, cv::getRotationMatrix2D(cv::Point2f(float(c.x), float(c.y)), 23.0, 1.0), big.size());
    cv::resize(big, cover, cv::Size(S, S), 0, 0, cv::INTER_AREA);
    shape = cover > 127;
    cv::Mat img(S, S, CV_8UC3);
    for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) {
            double a = cover.at<uint8_t>(y, x) / 255.0;
            img.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(255 * (1 - a) + 40 * a), uint8_t(255 * (1 - a) + 170 * a),
                                                uint8_t(255 * (1 - a) + 60 * a));
        }
    // A camera's blur and noise.
    cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
    cv::Mat noise(img.size(), CV_16SC3);
    cv::RNG(7).fill(noise, cv::RNG::NORMAL, 0, 3);
    img.convertTo(img, CV_16SC3);
    img += noise;
    img.convertTo(img, CV_8UC3);
    cv::Mat mask;
    cv::dilate(shape, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(31, 31)));
    // Fill the donut's hole in the mask: the object's outline is what the RGB-D cut gives.
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(mask, contours, -1, 255, cv::FILLED);
    // Keypoints along the shape's outline (its only texture), every 12 px; small (8 px: a
    // SIFT descriptor spans 6 sizes), so that each sees a piece of edge, not the whole shape.
    std::vector<std::vector<cv::Point>> outline;
    cv::findContours(shape.clone(), outline, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    std::vector<cv::KeyPoint> kps;
    for (const auto& c : outline)
        for (size_t i = 0; i < c.size(); i += 12) kps.emplace_back(cv::Point2f(float(c[i].x), float(c[i].y)), 3.f);
    return {img, mask, kps};
}

// The Gray-SIFT signatures' histogram intersections between every pair of shapes (printed as a
// table too), and the range off the diagonal.
nlohmann::json intersectionTable(const std::vector<std::string>& names, const std::vector<ObjectView>& views,
                                 RgbdFeatureParams fp) {
    fp.vocabulary_gray = std::min(fp.vocabulary_gray, 12);  // one material, few distinct edges: a small vocabulary
    RgbdClassifier classifier(fp);
    for (size_t i = 0; i < names.size(); ++i) classifier.addView(names[i], views[i]);
    classifier.build();
    nlohmann::json matrix = nlohmann::json::array();
    double offMin = 1, offMax = 0;
    std::printf("%s orientation, histogram intersection (%%):\n%12s", fp.orientation.c_str(), "");
    for (const auto& n : names) std::printf(" %10s", n.c_str());
    std::printf("\n");
    for (size_t i = 0; i < names.size(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        std::printf("%12s", names[i].c_str());
        auto hi = classifier.signature(views[i], RgbdFeature::Gray);
        for (size_t j = 0; j < names.size(); ++j) {
            double s = histogramIntersection(hi, classifier.signature(views[j], RgbdFeature::Gray));
            row.push_back(s);
            std::printf(" %10.0f", 100 * s);
            if (i != j) offMin = std::min(offMin, s), offMax = std::max(offMax, s);
        }
        std::printf("\n");
        matrix.push_back(row);
    }
    return {{"matrix", matrix}, {"off_diagonal_min", offMin}, {"off_diagonal_max", offMax}, {"keypoints", [&] {
                 nlohmann::json a = nlohmann::json::array();
                 for (const auto& v : views) a.push_back(v.keypoints.size());
                 return a;
             }()}};
}

}  // namespace

int runRadialShapes(const Args& args, hw::Settings& settings) {
    std::string jsonPath = args.require("json");
    // Artificial objects that differ only in shape: one green material on white, as in Figure 4.1.
    const std::vector<std::string> names = {"arbitrary", "circle", "donut", "square", "rectangle"};
    std::vector<ObjectView> views[2];
    for (const auto& n : names) {
        const ShapeImage shape = drawShape(n);
        std::vector<cv::KeyPoint> kps = shape.keypoints;
        for (int k = 0; k < 2; ++k) {
            RgbdFeatureParams fp = settings.rgbd;
            fp.orientation = k == 0 ? "local" : "radial";
            views[k].push_back(extractObjectView(shape.image, shape.mask, fp, &kps));
        }
    }
    nlohmann::json doc = {{"shapes", names}};
    for (int k = 0; k < 2; ++k) {
        RgbdFeatureParams fp = settings.rgbd;
        fp.orientation = k == 0 ? "local" : "radial";
        doc[fp.orientation] = intersectionTable(names, views[k], fp);
    }
    doc["paper"] = {{"local_range", {0.86, 1.0}}, {"radial_range", {0.10, 0.85}}};
    writeJson(doc, jsonPath);
    return 0;
}

}  // namespace heft::app
