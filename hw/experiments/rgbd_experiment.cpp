#include "hw/experiments/rgbd_experiment.h"

#include "core/rgbd/rgbd_classifier.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <map>
#include <random>

namespace heft::hw::experiments {

namespace {

struct Scene {
    sim::RgbdCapture capture;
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
Scene prepareScene(sim::RgbdSimulator& sim, const Settings& settings,
                   const std::vector<sim::PlacedObject>& placed, unsigned seed) {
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
                                  const sim::RgbdSimulator& sim, const Settings& settings) {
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

void RgbdOptions::validate() const {
    if (objects < 2) throw Error("--objects must be at least 2");
    if (scenes < 1) throw Error("--scenes must be at least 1");
}

int truthOfSegment(const sim::RgbdCapture& c, const Extraction& e, int cluster) {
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

RgbdResult runRgbdExperiment(const RgbdOptions& options, const Settings& settings, const ExperimentHooks& hooks) {
    using Clock = std::chrono::steady_clock;
    options.validate();
    const int nObjects = options.objects, nScenes = options.scenes;
    const unsigned seed = unsigned(settings.sim.seed);
    ExperimentProgress progress(hooks, "rgbd", nObjects + nScenes);
    sim::RgbdSimParams simParams = settings.rgbdSim;
    simParams.objects = nObjects;
    sim::RgbdSimulator sim(simParams, seed);
    auto t0 = Clock::now();
    std::vector<Scene> training, tests;
    for (int m = 0; m < nObjects; ++m) {
        progress.stopIfAsked();
        training.push_back(prepareScene(sim, settings, sim.trainingScene(m, seed * 7919u + unsigned(m)), seed * 31u + unsigned(m)));
        progress.next();
        progress.line("experiment rgbd: training view " + std::to_string(m + 1) + "/" + std::to_string(nObjects));
    }
    std::mt19937 rng(seed + 4242);
    std::uniform_int_distribution<int> count(3, std::min(7, nObjects));
    for (int s = 0; s < nScenes; ++s) {
        progress.stopIfAsked();
        tests.push_back(prepareScene(sim, settings, sim.clutteredScene(count(rng), seed * 104729u + unsigned(s)),
                                     seed * 131u + unsigned(s) + 1000));
        progress.next();
        progress.line("experiment rgbd: scene " + std::to_string(s + 1) + "/" + std::to_string(nScenes));
    }
    RgbdResult result;
    result.options = options, result.seed = seed;
    result.prepare_s = std::chrono::duration<double>(Clock::now() - t0).count();
    OrientationScore last;
    int trainingFailures = 0;
    for (const char* orientation : {"radial", "local"}) {
        OrientationScore score = scoreOrientation(orientation, training, tests, sim, settings);
        trainingFailures += score.trainingFailures;
        for (RgbdFeature f : kFeatures) {
            double rate = score.present ? double(score.correct[f]) / score.present : 0;
            result.rows.push_back({orientation, rgbdFeatureName(f), rate, score.correct[f], score.present, score.train_s, score.confusion[f]});
            char line[200];
            std::snprintf(line, sizeof line, "  %-7s %-8s recognition rate %.3f (%d of %d objects in %d scenes)", orientation,
                          rgbdFeatureName(f), rate, score.correct[f], score.present, nScenes);
            progress.report(line);
        }
        last = std::move(score);
    }
    result.objectsInScenes = last.present, result.objectsSegmented = last.segmentedPresent;
    result.trainingViewsWithoutObject = trainingFailures / 2;
    return result;
}

nlohmann::json toJson(const RgbdResult& r) {
    nlohmann::json rows = nlohmann::json::array();
    for (const RgbdRow& row : r.rows)
        rows.push_back({{"orientation", row.orientation},
                        {"feature", row.feature},
                        {"recognition_rate", row.recognitionRate},
                        {"correct", row.correct},
                        {"objects", row.objects},
                        {"training_s", row.training_s},
                        {"confusion", row.confusion}});
    return {{"objects", r.options.objects},
            {"scenes", r.options.scenes},
            {"seed", r.seed},
            {"objects_in_scenes", r.objectsInScenes},
            {"objects_segmented", r.objectsSegmented},
            {"training_views_without_object", r.trainingViewsWithoutObject},
            {"segmentation_rate", r.segmentationRate()},
            {"rows", rows},
            {"paper", {{"fused_radial_recognition_rate", 0.79}}},
            {"prepare_s", r.prepare_s}};
}

}  // namespace heft::hw::experiments
