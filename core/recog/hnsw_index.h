#pragma once
// The recognizer's nearest-neighbour search over SIFT's own bytes with hnswlib's hierarchical
// navigable small-world graph (issue 44: chosen over OpenCV's FLANN KD-trees and FAISS's inverted
// files by measurement, docs/results.md). Built once over the database's descriptors and kept
// beside it (DB.hnsw, with DB.hnsw.json saying what it was built over) and opened by mapping the
// file: its nodes are searched where they lie, shared between processes, nothing copied. A file is
// used only when its key matches and its structure holds: its header, size and upper layers are
// checked on open, and its bottom layer (the bulk: hnswlib's search trusts it) where the search
// follows it, so a stale or cut short file means a rebuild and a damaged link a Damaged error
// (the recognizer then rebuilds), never a wrong neighbour list or a crash; `heft db check`
// checks every link. Built by one thread in insertion
// order: the same descriptors give the same graph, and so the same neighbours, in every process.
#include "core/error.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace heft {

struct HnswParams {
    int m = 16;                 // links per node and layer (twice as many in the bottom layer)
    int efConstruction = 100;   // candidates kept while linking a new node
    int ef = 64;                // candidates kept while searching (at least the neighbours asked for)
};

class HnswIndex {
public:
    // What a search of an opened graph throws when it meets a damaged link or label: the
    // recognizer builds the graph anew (Recognizer::matchAll).
    struct Damaged : Error {
        using Error::Error;
    };
    // `data`: rows of 128 bytes (CV_8U), kept by the caller as long as the index.
    static std::unique_ptr<HnswIndex> build(const cv::Mat& data, const HnswParams& params);
    // The index stored at `path` for `rows` rows under `key`; null when absent, stale or not intact.
    static std::unique_ptr<HnswIndex> load(const std::string& path, const std::string& key, int rows,
                                           const HnswParams& params, std::string* problem = nullptr);
    ~HnswIndex();
    // Best effort: false (and nothing left behind) when the folder cannot be written. A built
    // index only: an opened one is its file.
    bool save(const std::string& path, const std::string& key) const;

    // The k nearest rows of each query (float rows of SIFT's values, rounded to bytes), nearest
    // first: row numbers (-1 where fewer exist) and squared L2 distances. Safe from many threads.
    // Damaged when the search meets a damaged link of an opened file.
    void knn(const cv::Mat& queries, int k, cv::Mat& indices, cv::Mat& distances) const;
    // The same with hnswlib's own searchKnn (no checks), for an index built here only (an opened
    // one has not hnswlib's per-node arrays): the benchmark's reference (heft_bench HnswSearch).
    void knnByHnswlib(const cv::Mat& queries, int k, cv::Mat& indices, cv::Mat& distances) const;
    int rows() const;
    // "" when the graph at `path` (with its key file) opens and every link and label of it is whole.
    static std::string fileProblem(const std::string& path);

private:
    struct Graph;
    explicit HnswIndex(std::unique_ptr<Graph> graph);
    std::unique_ptr<Graph> graph_;
};

}  // namespace heft
