// Recognition of one real photograph against databases of image-learned objects, beside SIFT
// extraction of the same photo (the floor: no recogniser can be faster than its features):
//   heft_bench --benchmark_filter=RecognizePhoto   10, 100 and 1,000 objects of 1,000 features
//   heft_bench --benchmark_filter=LayoutRegions    the layout check's regions of the same photo
// The counter sift_ratio is the time per photo over SIFT's on it. The database's descriptors are
// real SIFT descriptors (of the museum's models, or graf1 without them), each object's drawn from
// them with noise, so that the KD-trees see the distribution they meet in use.
#include "core/recog/layout.h"
#include "core/recog/recognizer.h"
#include "core/recog/stereo_scene.h"
#include "core/sift_features.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <random>

using namespace heft;
namespace fs = std::filesystem;

namespace {

constexpr int kFeaturesPerObject = 1000;

fs::path sharedData(const std::string& rel) { return fs::path(HEFT_SHARED_DATA) / rel; }

struct PhotoCase {
    cv::Mat image;
    SceneFeatures scene;
    double sift_ms = 0;
    cv::Mat pool;  // real descriptors the objects are drawn from
};

const PhotoCase* photoCase() {
    static std::unique_ptr<PhotoCase> c;
    static bool tried = false;
    if (tried) return c.get();
    tried = true;
    fs::path photo = sharedData("recognition/museum/queries/00004.jpg"), source = sharedData("recognition/museum/models/bbdd_00161.jpg");
    if (!fs::exists(photo)) photo = sharedData("recognition/box_in_scene.png"), source = sharedData("recognition/graf1.png");
    cv::Mat image = cv::imread(photo.string()), other = cv::imread(source.string());
    if (image.empty() || other.empty()) return nullptr;
    c = std::make_unique<PhotoCase>();
    c->image = image;
    SiftExtractor sift{SiftParams{}};
    auto t0 = std::chrono::steady_clock::now();
    ImageFeatures f = sift.extract(image);
    c->sift_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    c->scene = imageScene(f, image.size());
    c->pool = sift.extract(other).descriptors;
    return c.get();
}

std::unique_ptr<Recognizer> database(int objects, const cv::Mat& pool) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> pick(0, pool.rows - 1);
    std::normal_distribution<float> noise(0.f, 12.f);
    std::uniform_real_distribution<float> x(0, 1000), y(0, 800), s(3, 30);
    db::ObjectFeatureSet set;
    set.descriptors.create(objects * kFeaturesPerObject, pool.cols, CV_32F);
    for (int o = 0; o < objects; ++o) {
        set.objectNames.push_back("painting " + std::to_string(o));
        for (int i = 0; i < kFeaturesPerObject; ++i) {
            const int row = o * kFeaturesPerObject + i;
            const float* from = pool.ptr<float>(pick(rng));
            float* to = set.descriptors.ptr<float>(row);
            for (int k = 0; k < pool.cols; ++k) to[k] = std::max(0.f, from[k] + noise(rng));
            set.objectOf.push_back(o), set.snapshotOf.push_back(o + 1), set.pointOf.push_back(int64_t(o) << 32 | i);
            set.keypoints.emplace_back(x(rng), y(rng));
            set.sizes_px.push_back(s(rng));
            set.positions_m.push_back(Eigen::Vector3f::Constant(NAN));
            set.imageSizeOf.emplace_back(1000, 800);
        }
    }
    return std::make_unique<Recognizer>(std::move(set), RecognitionParams{});
}

}  // namespace

static void BM_RecognizePhoto(benchmark::State& state) {
    const PhotoCase* c = photoCase();
    if (!c) {
        state.SkipWithError("no photographs in ../shared/data/recognition");
        return;
    }
    static std::map<int, std::unique_ptr<Recognizer>> built;  // built once per size: the index is kept in use too
    auto& recognizer = built[int(state.range(0))];
    if (!recognizer) recognizer = database(int(state.range(0)), c->pool);
    double total_ms = 0;
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(recognizer->recognize(c->scene));
        total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    state.counters["database_features"] = double(recognizer->featureCount());
    state.counters["scene_features"] = double(c->scene.points.size());
    state.counters["sift_ms"] = c->sift_ms;
    state.counters["sift_ratio"] = total_ms / double(std::max<int64_t>(1, state.iterations())) / c->sift_ms;
}
BENCHMARK(BM_RecognizePhoto)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// The layout check's share of a photo (recog.layout): its quadrilateral regions found, rectified
// and reduced to layouts, over SIFT's time on the same photo.
static void BM_LayoutRegions(benchmark::State& state) {
    const PhotoCase* c = photoCase();
    if (!c) {
        state.SkipWithError("no photographs in ../shared/data/recognition");
        return;
    }
    double total_ms = 0;
    size_t regions = 0;
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        auto found = layoutRegions(c->image, QuadParams{});
        total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        regions = found.size();
        benchmark::DoNotOptimize(found);
    }
    state.counters["regions"] = double(regions);
    state.counters["sift_ms"] = c->sift_ms;
    state.counters["sift_ratio"] = total_ms / double(std::max<int64_t>(1, state.iterations())) / c->sift_ms;
}
BENCHMARK(BM_LayoutRegions)->Unit(benchmark::kMillisecond);
