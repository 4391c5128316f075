// Benchmarks of the object database and recognition:
//   heft_bench --benchmark_filter=Db          insert rate, and loading a 1-million-feature database
//   heft_bench --benchmark_filter=Recognize   time per frame against 10, 100 and 1000 objects
#include "core/db/object_database.h"
#include "core/recog/recognizer.h"
#include "core/teach/descriptor.h"
#include "synthetic_snapshot.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <filesystem>
#include <random>
#include <thread>

using namespace heft;
namespace fs = std::filesystem;

namespace {

fs::path benchDb(const std::string& name) {
    fs::path p = fs::temp_directory_path() / ("heft-bench-" + name + ".heftdb");
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(p.string() + suffix);
    return p;
}

}  // namespace

// One transaction per snapshot of 50 features, as a teaching session writes.
static void BM_DbInsertPerSnapshot(benchmark::State& state) {
    auto path = benchDb("insert");
    db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
    int64_t session = database.beginSession(db::SessionKind::ObjectTeaching, "o", "bench", "{}");
    std::mt19937 rng(1);
    std::vector<Snapshot> snaps;
    for (int i = 0; i < 64; ++i) snaps.push_back(syntheticSnapshot(i, 50, rng));
    int n = 0;
    for (auto _ : state) {
        Snapshot s = snaps[size_t(n % 64)];
        s.number = n++;
        database.addSnapshot(session, s);
    }
    state.SetItemsProcessed(int64_t(n) * 50);
    state.counters["features_per_s"] = benchmark::Counter(double(n) * 50, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DbInsertPerSnapshot)->Unit(benchmark::kMillisecond);

// An import: many snapshots in one transaction (merge, import).
static void BM_DbInsertBatched(benchmark::State& state) {
    std::mt19937 rng(2);
    db::DatabaseContents c;
    db::SessionRecord s;
    s.kind = db::SessionKind::ObjectTeaching, s.object = "o", s.started = "2026-01-01T00:00:00Z";
    for (int i = 0; i < 200; ++i) s.snapshots.push_back(syntheticSnapshot(i, 50, rng));
    c.sessions.push_back(s);
    int64_t features = 0;
    for (auto _ : state) {
        state.PauseTiming();
        auto path = benchDb("batched");
        db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
        state.ResumeTiming();
        database.import(c);
        features += 200 * 50;
    }
    state.counters["features_per_s"] = benchmark::Counter(double(features), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DbInsertBatched)->Unit(benchmark::kMillisecond);

// Loading every object feature of a database of 1 million features (what recognition loads).
static void BM_DbLoadMillionFeatures(benchmark::State& state) {
    auto path = fs::temp_directory_path() / "heft-bench-million.heftdb";
    if (!fs::exists(path)) {
        db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadWrite);
        database.import(syntheticContents(100, 200, 50, 3));
    }
    db::ObjectDatabase database(path.string(), db::ObjectDatabase::Access::ReadOnly);
    loadObjectFeatures(state, database);
    state.counters["file_MiB"] = double(fs::file_size(path)) / (1024.0 * 1024.0);
}
BENCHMARK(BM_DbLoadMillionFeatures)->Unit(benchmark::kMillisecond)->Iterations(3);

// Recognition of a 300-feature stereo frame (a third of them views of database points) against
// N objects x 18 snapshots x 10 object features.
static void BM_Recognize(benchmark::State& state) {
    int objects = int(state.range(0));
    std::mt19937 rng(4);
    std::vector<TaughtObject> taught;
    db::ObjectFeatureSet set;
    std::vector<cv::Mat> rows;
    for (int o = 0; o < objects; ++o) {
        set.objectNames.push_back("object " + std::to_string(o));
        for (int s = 0; s < 18; ++s) {
            Snapshot snap = syntheticSnapshot(s, 10, rng);
            for (int i = 0; i < 10; ++i) {
                set.objectOf.push_back(o), set.snapshotOf.push_back(o * 100 + s), set.pointOf.push_back(o * 1000 + i);
                set.keypoints.push_back(snap.features[size_t(i)].feature.left.pt);
                set.positions_m.push_back(snap.features[size_t(i)].feature.position_m.cast<float>());
                set.imageSizeOf.push_back(snap.imageSize);
                rows.push_back(snap.descriptors.row(i));
            }
        }
    }
    cv::vconcat(rows, set.descriptors);
    SceneFeatures scene;
    Snapshot noise = syntheticSnapshot(0, 300, rng);
    scene.descriptors = noise.descriptors.clone();
    for (int i = 0; i < 300; ++i) {
        scene.points.push_back(noise.features[size_t(i)].feature.left.pt);
        scene.positions_m.push_back(noise.features[size_t(i)].feature.position_m.cast<float>());
        if (i % 3 == 0) set.descriptors.row((i * 7919) % set.descriptors.rows).copyTo(scene.descriptors.row(i));
    }
    size_t features = size_t(set.descriptors.rows);
    Recognizer recognizer(std::move(set), RecognitionParams{});
    // Arg 1: OpenCV's worker threads as the product has them (0: all cores) or one (1), which
    // shows what searching blocks of the scene's features on the cores brings.
    const int previous = cv::getNumThreads();
    if (state.range(1) > 0) cv::setNumThreads(int(state.range(1)));
    double matchMs = 0, geometryMs = 0;
    int64_t runs = 0;
    for (auto _ : state) {
        // On a thread of its own, as the window's engine runs it: on the benchmark's main thread
        // OpenCV's parallel_for_ was seen to run its tasks one after the other.
        Recognition r;
        std::thread worker([&] { r = recognizer.recognize(scene); });
        worker.join();
        matchMs += r.match_ms, geometryMs += r.geometry_ms, ++runs;
        benchmark::DoNotOptimize(r);
    }
    state.counters["database_features"] = double(features);
    state.counters["match_ms"] = matchMs / double(std::max<int64_t>(runs, 1));        // the neighbour search
    state.counters["geometry_ms"] = geometryMs / double(std::max<int64_t>(runs, 1));  // rigid checks, top-down
    cv::setNumThreads(previous);
    state.SetLabel(state.range(1) > 0 ? "OpenCV threads 1" : "OpenCV threads default");
}
BENCHMARK(BM_Recognize)->ArgsProduct({{10, 100, 1000, 10000}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();
