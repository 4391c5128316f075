// The shared store against the file (issue 42), on the same machine:
//   heft_bench --benchmark_filter=store   teaching writes with 1, 2 and 4 writers at once, and
//                                         recognition's feature load, on SQLite and PostgreSQL
// The PostgreSQL runs need a server database in HEFT_BENCH_POSTGRES (a URI); without it they are
// skipped. tests/bench/postgres_bench.sh starts a private cluster and runs them with one.
#include "core/db/object_database.h"
#include "synthetic_snapshot.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace heft;
namespace fs = std::filesystem;

namespace {

// The store a benchmark writes: a fresh SQLite file, or the server database emptied.
std::string freshStore(bool server, const std::string& name) {
    if (server) {
        const char* uri = std::getenv("HEFT_BENCH_POSTGRES");
        db::ObjectDatabase database(uri, db::ObjectDatabase::Access::ReadWrite, 60000);
        for (const auto& o : database.objects()) database.deleteObject(o.name);
        return uri;
    }
    fs::path p = fs::temp_directory_path() / ("heft-bench-store-" + name + ".heftdb");
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(p.string() + suffix);
    return p.string();
}

bool skipWithoutServer(benchmark::State& state, bool server) {
    if (!server || std::getenv("HEFT_BENCH_POSTGRES")) return false;
    state.SkipWithError("HEFT_BENCH_POSTGRES is not set (tests/bench/postgres_bench.sh sets it)");
    return true;
}

// N teaching sessions at once, each its own connection (as N robots are): begin, 20 snapshots of
// 50 features (one transaction each, as the engine writes them), end.
void storeWriters(benchmark::State& state, bool server) {
    if (skipWithoutServer(state, server)) return;
    const int writers = int(state.range(0));
    std::mt19937 rng(5);
    std::vector<Snapshot> snapshots;
    for (int i = 0; i < 20; ++i) snapshots.push_back(syntheticSnapshot(i, 50, rng));
    int64_t written = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const std::string store = freshStore(server, "writers");
        { db::ObjectDatabase create(store, db::ObjectDatabase::Access::ReadWrite); }
        state.ResumeTiming();
        std::vector<std::thread> threads;
        for (int w = 0; w < writers; ++w)
            threads.emplace_back([&, w] {
                db::ObjectDatabase database(store, db::ObjectDatabase::Access::ReadWrite, 60000);
                int64_t s = database.beginSession(db::SessionKind::ObjectTeaching, "object " + std::to_string(w), "bench", "{}");
                for (const Snapshot& snap : snapshots) database.addSnapshot(s, snap);
                database.endSession(s, 100, 15, db::ObjectDatabase::OtherSessions::Replace);
            });
        for (auto& t : threads) t.join();
        written += writers * int64_t(snapshots.size());
    }
    state.counters["snapshots_per_s"] = benchmark::Counter(double(written), benchmark::Counter::kIsRate);
    state.SetLabel(server ? "PostgreSQL" : "SQLite");
}

// Every object feature of 20 objects x 100 snapshots x 50 features (100 000), as recognition
// loads them before it builds or loads its index.
void storeFeatureLoad(benchmark::State& state, bool server) {
    if (skipWithoutServer(state, server)) return;
    const std::string store = freshStore(server, "load");
    {
        db::ObjectDatabase database(store, db::ObjectDatabase::Access::ReadWrite);
        database.import(syntheticContents(20, 100, 50, 6));
    }
    db::ObjectDatabase database(store, db::ObjectDatabase::Access::ReadOnly);
    loadObjectFeatures(state, database);
    state.SetLabel(server ? "PostgreSQL" : "SQLite");
}

}  // namespace

BENCHMARK_CAPTURE(storeWriters, sqlite, false)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(storeWriters, postgres, true)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(storeFeatureLoad, sqlite, false)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(storeFeatureLoad, postgres, true)->Unit(benchmark::kMillisecond)->Iterations(5);
