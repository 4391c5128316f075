#include "core/recog/hnsw_index.h"

#include "core/error.h"
#include "core/io/mapped_file.h"
#include "core/teach/descriptor.h"

#include <hnswlib/hnswlib.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <queue>
#include <vector>

namespace heft {

namespace {

constexpr const char* kFormat = "heft-hnsw-index/1";
constexpr size_t kSeed = 100;  // hnswlib's level draws: any fixed value gives one graph per data

// hnswlib 0.6.2's file: this header, then every node's bottom layer (links, vector, label), then
// per node its upper layers (a byte count and the links).
struct FileHeader {
    size_t offsetLevel0, maxElements, count, bytesPerNode, labelOffset, dataOffset;
    int maxLevel;
    unsigned int entryPoint;
    size_t maxM, maxM0, m;
    double mult;
    size_t efConstruction;
};
constexpr size_t kHeaderBytes = 96;

FileHeader readHeader(const unsigned char* p) {
    FileHeader h {};
    auto take = [&p](auto& v) {
        std::memcpy(&v, p, sizeof v);
        p += sizeof v;
    };
    take(h.offsetLevel0), take(h.maxElements), take(h.count), take(h.bytesPerNode), take(h.labelOffset);
    take(h.dataOffset), take(h.maxLevel), take(h.entryPoint), take(h.maxM), take(h.maxM0), take(h.m);
    take(h.mult), take(h.efConstruction);
    return h;
}

// What hnswlib's reader would trust, checked against what this build writes for `rows` rows.
std::string headerProblem(const MappedFile& file, int rows, const HnswParams& p) {
    if (file.size() < kHeaderBytes) return "its header is cut short";
    const FileHeader h = readHeader(file.data());
    const size_t links0 = size_t(2 * p.m) * sizeof(hnswlib::tableint) + sizeof(hnswlib::linklistsizeint);
    const size_t node = links0 + kSiftDescriptorSize + sizeof(hnswlib::labeltype);
    if (h.offsetLevel0 != 0 || h.count != size_t(rows) || h.maxElements != size_t(rows)) return "built over another number of rows";
    if (h.m != size_t(p.m) || h.maxM != size_t(p.m) || h.maxM0 != size_t(2 * p.m) || h.efConstruction != size_t(p.efConstruction))
        return "built with other parameters";
    if (h.bytesPerNode != node || h.dataOffset != links0 || h.labelOffset != links0 + kSiftDescriptorSize)
        return "its nodes are not of 128 bytes";
    if (h.maxLevel < 0 || h.maxLevel > 64 || (rows > 0 && h.entryPoint >= unsigned(rows))) return "its entry point is outside";
    if ((file.size() - kHeaderBytes) / node < size_t(rows)) return "its nodes are cut short";
    return {};
}

}  // namespace

struct HnswIndex::Graph {
    hnswlib::L2SpaceI space{size_t(kSiftDescriptorSize)};  // before the graph: it points into this
    std::shared_ptr<const MappedFile> mapping;             // an opened graph's nodes and links are in it
    std::unique_ptr<hnswlib::HierarchicalNSW<int>> hnsw;
    std::string path;                                      // the file it was opened from, for messages

    // The nodes with upper layers (about one in M), in id order, with their layer counts and
    // links: hnswlib keeps a pointer and a count per node (12 bytes each), which search never needs.
    std::vector<hnswlib::tableint> upperIds;
    std::vector<int> upperLevels;
    std::vector<const char*> upperLinks;

    ~Graph() {
        if (!mapping || !hnsw) return;
        // The mapping's memory is not hnswlib's to free, and it was given no per-node arrays.
        hnsw->data_level0_memory_ = nullptr;
        hnsw->cur_element_count = 0;
    }

    int levelOf(hnswlib::tableint id) const {
        const auto it = std::lower_bound(upperIds.begin(), upperIds.end(), id);
        return it != upperIds.end() && *it == id ? upperLevels[size_t(it - upperIds.begin())] : 0;
    }
    // A node's links at a layer it has: a count, then the ids.
    const unsigned int* linksAt(hnswlib::tableint id, int level) const {
        if (level == 0) return reinterpret_cast<const unsigned int*>(hnsw->get_linklist0(id));
        const size_t u = size_t(std::lower_bound(upperIds.begin(), upperIds.end(), id) - upperIds.begin());
        return reinterpret_cast<const unsigned int*>(upperLinks[u] + size_t(level - 1) * hnsw->size_links_per_element_);
    }

    // A graph hnswlib built: its upper layers as above.
    void listUpperLayers() {
        for (size_t i = 0; i < hnsw->cur_element_count; ++i)
            if (hnsw->element_levels_[i] > 0)
                upperIds.push_back(hnswlib::tableint(i)), upperLevels.push_back(hnsw->element_levels_[i]),
                    upperLinks.push_back(hnsw->linkLists_[i]);
    }

    // The graph in `file` (its header checked by headerProblem) as hnswlib's own, without copying
    // it: the nodes and their upper layers point into the mapping, which search only reads.
    // hnswlib's reader would copy every node, look each label up in a hash map and take a lock
    // per node, all of which search never uses: seconds for a million nodes.
    std::string open(std::shared_ptr<const MappedFile> file) {
        const FileHeader h = readHeader(file->data());
        auto g = std::make_unique<hnswlib::HierarchicalNSW<int>>(&space);  // hnswlib's empty graph: every field set below
        g->max_elements_ = h.maxElements, g->cur_element_count = h.count, g->size_data_per_element_ = h.bytesPerNode;
        g->M_ = h.m, g->maxM_ = h.maxM, g->maxM0_ = h.maxM0, g->ef_construction_ = h.efConstruction, g->ef_ = 10;
        g->mult_ = h.mult, g->revSize_ = 1.0 / h.mult, g->maxlevel_ = h.maxLevel, g->enterpoint_node_ = h.entryPoint;
        g->size_links_per_element_ = h.maxM * sizeof(hnswlib::tableint) + sizeof(hnswlib::linklistsizeint);
        g->size_links_level0_ = h.maxM0 * sizeof(hnswlib::tableint) + sizeof(hnswlib::linklistsizeint);
        g->offsetData_ = h.dataOffset, g->offsetLevel0_ = h.offsetLevel0, g->label_offset_ = h.labelOffset;
        g->num_deleted_ = 0, g->metric_hops = 0, g->metric_distance_computations = 0;
        g->data_size_ = space.get_data_size(), g->fstdistfunc_ = space.get_dist_func();
        g->dist_func_param_ = space.get_dist_func_param();
        g->visited_list_pool_ = new hnswlib::VisitedListPool(1, int(std::max<size_t>(1, h.count)));
        g->linkLists_ = nullptr;
        g->data_level0_memory_ = const_cast<char*>(reinterpret_cast<const char*>(file->data() + kHeaderBytes));
        mapping = file;
        hnsw = std::move(g);
        // The upper layers: per node a byte count and its links, the counts checked before use.
        size_t at = kHeaderBytes + h.count * h.bytesPerNode;
        for (size_t i = 0; i < h.count; ++i) {
            uint32_t bytes = 0;
            if (file->size() - at < sizeof bytes) return "its upper layers are cut short";
            std::memcpy(&bytes, file->data() + at, sizeof bytes);
            at += sizeof bytes;
            if (bytes % hnsw->size_links_per_element_ != 0 || bytes / hnsw->size_links_per_element_ > size_t(h.maxLevel) ||
                bytes > file->size() - at)
                return "a node's upper layers are not what its count says";
            if (bytes) {
                upperIds.push_back(hnswlib::tableint(i)), upperLevels.push_back(int(bytes / hnsw->size_links_per_element_));
                upperLinks.push_back(reinterpret_cast<const char*>(file->data() + at));
            }
            at += bytes;
        }
        if (at != file->size()) return "it has bytes after its last node";
        return problem(false);
    }

    // Every node's upper layers: their links within bounds and to nodes that have the layer (the
    // greedy descent follows them); with `bottom` also the bottom layer and the labels. On open
    // only the upper layers (a node in M has any) are checked: the bottom layer, the bulk, is
    // checked where a search follows it (search), and whole by `heft db check`.
    std::string problem(bool bottom) const {
        const auto& g = *hnsw;
        const size_t n = g.cur_element_count;
        auto linksProblem = [&](const unsigned int* list, int level) -> std::string {
            const size_t count = g.getListCount(const_cast<unsigned int*>(list));
            if (count > (level == 0 ? g.maxM0_ : g.maxM_)) return "a node has more links than allowed";
            for (size_t k = 1; k <= count; ++k)
                if (list[k] >= n || (level > 0 && levelOf(list[k]) < level)) return "a link leads outside the graph";
            return {};
        };
        for (size_t u = 0; u < upperIds.size(); ++u) {
            if (upperLevels[u] > g.maxlevel_) return "a node has a layer beyond the graph's";
            for (int l = 1; l <= upperLevels[u]; ++l)
                if (std::string bad = linksProblem(linksAt(upperIds[u], l), l); !bad.empty()) return bad;
        }
        if (n > 0 && levelOf(g.enterpoint_node_) != g.maxlevel_) return "its entry point is not on its top layer";
        for (size_t i = 0; bottom && i < n; ++i) {
            if (g.getExternalLabel(hnswlib::tableint(i)) != i) return "a node is labelled with another row";
            if (std::string bad = linksProblem(linksAt(hnswlib::tableint(i), 0), 0); !bad.empty()) return bad;
        }
        return {};
    }

    [[noreturn]] void damaged(const char* why) const { throw HnswIndex::Damaged(path + ": " + why); }

    // hnswlib's searchKnn (0.6.2) step for step, so the same neighbours, with what it trusts
    // checked as it is followed: a bottom-layer node's link count and every link and label.
    // The k nearest rows of `q` into idx and dist, nearest first.
    void search(const uint8_t* q, size_t k, int* idx, float* dist) const {
        const auto& g = *hnsw;
        const size_t n = g.cur_element_count;
        if (n == 0) return;
        auto distance = [&](hnswlib::tableint id) { return g.fstdistfunc_(q, g.getDataByInternalId(id), g.dist_func_param_); };
        hnswlib::tableint current = g.enterpoint_node_;
        int currentDistance = distance(current);
        for (int level = g.maxlevel_; level > 0; --level)  // upper layers: checked on open
            for (bool changed = true; changed;) {
                changed = false;
                const unsigned int* list = linksAt(current, level);
                const int size = g.getListCount(const_cast<unsigned int*>(list));
                for (int i = 0; i < size; ++i)
                    if (const int d = distance(list[1 + i]); d < currentDistance)
                        currentDistance = d, current = list[1 + i], changed = true;
            }
        using Candidate = std::pair<int, hnswlib::tableint>;
        struct ByFirst {
            bool operator()(const Candidate& a, const Candidate& b) const { return a.first < b.first; }
        };
        std::priority_queue<Candidate, std::vector<Candidate>, ByFirst> top, candidates;
        const size_t ef = std::max(g.ef_, k);
        hnswlib::VisitedList* visited = g.visited_list_pool_->getFreeVisitedList();
        struct Release {
            hnswlib::VisitedListPool* pool;
            hnswlib::VisitedList* list;
            ~Release() { pool->releaseVisitedList(list); }
        } release{g.visited_list_pool_, visited};
        const hnswlib::vl_type tag = visited->curV;
        int lowerBound = currentDistance;
        top.emplace(currentDistance, current);
        candidates.emplace(-currentDistance, current);
        visited->mass[current] = tag;
        while (!candidates.empty()) {
            const Candidate nearest = candidates.top();
            if (-nearest.first > lowerBound) break;
            candidates.pop();
            const auto* list = reinterpret_cast<const unsigned int*>(g.get_linklist0(nearest.second));
            const size_t size = g.getListCount(const_cast<unsigned int*>(list));
            if (size > g.maxM0_) damaged("a node has more links than allowed");
            for (size_t j = 1; j <= size; ++j) {
                const hnswlib::tableint id = list[j];
                if (id >= n) damaged("a link leads outside the graph");
                if (j < size && list[j + 1] < n) __builtin_prefetch(g.getDataByInternalId(list[j + 1]));
                if (visited->mass[id] == tag) continue;
                visited->mass[id] = tag;
                const int d = distance(id);
                if (top.size() < ef || lowerBound > d) {
                    candidates.emplace(-d, id);
                    top.emplace(d, id);
                    if (top.size() > ef) top.pop();
                    if (!top.empty()) lowerBound = top.top().first;
                }
            }
        }
        while (top.size() > k) top.pop();
        // hnswlib hands these over in a queue ordered by distance, then row: so are ties here.
        std::vector<Candidate> found;
        for (; !top.empty(); top.pop()) found.push_back(top.top());
        std::sort(found.begin(), found.end());
        for (size_t at = 0; at < found.size(); ++at) {
            if (g.getExternalLabel(found[at].second) != found[at].second) damaged("a node is labelled with another row");
            idx[at] = int(found[at].second), dist[at] = float(found[at].first);
        }
    }
};

HnswIndex::HnswIndex(std::unique_ptr<Graph> graph) : graph_(std::move(graph)) {}
HnswIndex::~HnswIndex() = default;

int HnswIndex::rows() const { return int(graph_->hnsw->cur_element_count); }

std::unique_ptr<HnswIndex> HnswIndex::build(const cv::Mat& data, const HnswParams& params) {
    CV_Assert(data.type() == CV_8U && data.cols == kSiftDescriptorSize);
    auto graph = std::make_unique<Graph>();
    graph->hnsw = std::make_unique<hnswlib::HierarchicalNSW<int>>(&graph->space, size_t(std::max(1, data.rows)), size_t(params.m),
                                                                   size_t(params.efConstruction), kSeed);
    for (int r = 0; r < data.rows; ++r) graph->hnsw->addPoint(data.ptr(r), hnswlib::labeltype(r));
    graph->hnsw->setEf(size_t(params.ef));
    graph->listUpperLayers();
    return std::unique_ptr<HnswIndex>(new HnswIndex(std::move(graph)));
}

std::unique_ptr<HnswIndex> HnswIndex::load(const std::string& path, const std::string& key, int rows, const HnswParams& params,
                                           std::string* problem) {
    auto fail = [&](std::string why) -> std::unique_ptr<HnswIndex> {
        if (problem) *problem = std::move(why);
        return nullptr;
    };
    const auto keyFile = MappedFile::open(path + ".json");
    if (!keyFile) return fail("absent");
    const auto stored = nlohmann::json::parse(keyFile->data(), keyFile->data() + keyFile->size(), nullptr, false);
    if (stored.is_discarded() || !stored.is_object() || stored.value("format", "") != kFormat ||
        stored.value("key", "") != key || stored.value("rows", -1) != rows)
        return fail("stale");
    const auto file = MappedFile::open(path);  // a FIFO or a device in its place is never read
    if (!file) return fail("absent");
    if (std::string bad = headerProblem(*file, rows, params); !bad.empty()) return fail(bad);
    if (stored.value("file_bytes", uint64_t(0)) != file->size()) return fail("its size is not what was written");
    auto graph = std::make_unique<Graph>();
    graph->path = path;
    if (std::string bad = graph->open(file); !bad.empty()) return fail(bad);
    graph->hnsw->setEf(size_t(params.ef));
    return std::unique_ptr<HnswIndex>(new HnswIndex(std::move(graph)));
}

bool HnswIndex::save(const std::string& path, const std::string& key) const {
    if (graph_->mapping) return false;  // an opened graph is its file already (and has no hnswlib arrays to write)
    const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
    const std::string keyTemporary = path + ".json.tmp-" + std::to_string(::getpid());
    std::error_code ec;
    try {
        graph_->hnsw->saveIndex(temporary);
        const auto size = std::filesystem::file_size(temporary);
        const auto& g = *graph_->hnsw;
        const nlohmann::json k = {{"format", kFormat}, {"key", key}, {"rows", rows()}, {"m", g.M_},
                                  {"ef_construction", g.ef_construction_}, {"file_bytes", size}};
        std::ofstream out(keyTemporary, std::ios::binary | std::ios::trunc);
        out << k.dump(1) << "\n";
        out.close();
        if (!out) throw std::runtime_error("unwritable");
        std::filesystem::rename(temporary, path);
        std::filesystem::rename(keyTemporary, path + ".json");
        return true;
    } catch (const std::exception&) {
        std::filesystem::remove(temporary, ec);
        std::filesystem::remove(keyTemporary, ec);
        return false;
    }
}

namespace {

// Each query (a row of SIFT's values as floats) as bytes, searched into its rows of the outputs.
template <class Search>
void searchEach(const cv::Mat& queries, int k, cv::Mat& indices, cv::Mat& distances, const Search& search) {
    indices.create(queries.rows, k, CV_32S);
    distances.create(queries.rows, k, CV_32F);
    indices.setTo(-1);
    distances.setTo(INFINITY);
    uint8_t q[kSiftDescriptorSize];
    for (int i = 0; i < queries.rows; ++i) {
        const float* f = queries.ptr<float>(i);
        for (int c = 0; c < kSiftDescriptorSize; ++c) q[c] = cv::saturate_cast<uint8_t>(f[c]);  // SIFT's values are bytes
        search(q, indices.ptr<int>(i), distances.ptr<float>(i));
    }
}

}  // namespace

void HnswIndex::knn(const cv::Mat& queries, int k, cv::Mat& indices, cv::Mat& distances) const {
    searchEach(queries, k, indices, distances, [&](const uint8_t* q, int* idx, float* dist) { graph_->search(q, size_t(k), idx, dist); });
}

void HnswIndex::knnByHnswlib(const cv::Mat& queries, int k, cv::Mat& indices, cv::Mat& distances) const {
    CV_Assert(!graph_->mapping);
    searchEach(queries, k, indices, distances, [&](const uint8_t* q, int* idx, float* dist) {
        auto found = graph_->hnsw->searchKnn(q, size_t(k));
        for (int at = int(found.size()) - 1; at >= 0; --at, found.pop()) idx[at] = int(found.top().second), dist[at] = float(found.top().first);
    });
}

std::string HnswIndex::fileProblem(const std::string& path) {
    const auto keyFile = MappedFile::open(path + ".json");
    if (!keyFile) return "its key file " + path + ".json is missing";
    const auto stored = nlohmann::json::parse(keyFile->data(), keyFile->data() + keyFile->size(), nullptr, false);
    if (stored.is_discarded() || !stored.is_object() || !stored.contains("m") || !stored.contains("ef_construction") ||
        !stored.contains("rows") || !stored.contains("key"))
        return "its key file " + path + ".json is not what Heft writes";
    try {
        HnswParams params;
        params.m = stored.at("m").get<int>(), params.efConstruction = stored.at("ef_construction").get<int>();
        std::string problem;
        auto index = load(path, stored.at("key").get<std::string>(), stored.at("rows").get<int>(), params, &problem);
        return index ? index->graph_->problem(true) : problem;
    } catch (const nlohmann::json::exception&) {
        return "its key file " + path + ".json is not what Heft writes";
    }
}

}  // namespace heft
