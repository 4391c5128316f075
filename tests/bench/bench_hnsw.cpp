// Heft's search of an hnswlib graph (core/recog/hnsw_index.cpp: hnswlib's steps, each bottom-layer
// link checked as it is followed) against hnswlib's own searchKnn over the same graph: what the
// checks cost. The same data, parameters and seed give both the same graph (one thread).
//   heft_bench --benchmark_filter=HnswSearch
#include "core/recog/hnsw_index.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>


namespace {

constexpr int kRows = 50000, kQueries = 2000, kNeighbours = 32;

struct Data {
    cv::Mat rows, queries;  // CV_8U; CV_32F (rows moved a little)
    Data() : rows(kRows, 128, CV_8U), queries(kQueries, 128, CV_32F) {
        cv::RNG rng(44);
        rng.fill(rows, cv::RNG::UNIFORM, 0, 120);
        for (int q = 0; q < kQueries; ++q) {
            rows.row(q * (kRows / kQueries)).convertTo(queries.row(q), CV_32F);
            cv::Mat noise(1, 128, CV_32F);
            rng.fill(noise, cv::RNG::NORMAL, 0, 6);
            queries.row(q) += noise;
        }
    }
};

const Data& data() {
    static const Data d;
    return d;
}

void BM_HnswSearch(benchmark::State& state) {
    const Data& d = data();
    static const auto index = heft::HnswIndex::build(d.rows, heft::HnswParams{});
    cv::Mat indices, distances;
    for (auto _ : state) {
        if (state.range(0) == 0) index->knnByHnswlib(d.queries, kNeighbours, indices, distances);
        else index->knn(d.queries, kNeighbours, indices, distances);
        benchmark::DoNotOptimize(indices.data);
    }
    state.SetLabel(state.range(0) == 0 ? "hnswlib searchKnn" : "Heft, checked");
}
BENCHMARK(BM_HnswSearch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
