#include "core/recog/kdtree_file.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace heft {

namespace {

// The file's parts, as FLANN 1.6.10 lays them out on a 64-bit machine.
struct Header {  // cvflann::IndexHeader
    char signature[16];
    char version[16];
    int32_t dataType;   // FLANN_FLOAT32 = 8
    int32_t indexType;  // FLANN_INDEX_KDTREE = 1
    uint64_t rows, cols;
};
static_assert(sizeof(Header) == 56);
struct Node {  // KDTreeIndex<L2<float>>::Node, saved whole: the children as pointers, null for none
    int32_t divfeat;  // a leaf: its row; otherwise the dimension it divides
    float divval;
    uint64_t child1, child2;
};
static_assert(sizeof(Node) == 24);

constexpr int32_t kFloat32 = 8, kKdTree = 1, kL2 = 1;

class Reader {
public:
    explicit Reader(const std::string& path) : file_(std::fopen(path.c_str(), "rb"), &std::fclose) {}
    bool open() const { return file_ != nullptr; }
    template <class T>
    bool read(T& out) {
        return std::fread(&out, sizeof out, 1, file_.get()) == 1;
    }
    bool atEnd() { return std::fgetc(file_.get()) == EOF; }

private:
    std::unique_ptr<FILE, int (*)(FILE*)> file_;
};

// One tree, in the preorder FLANN writes it, walked with a stack of its own (not recursion).
std::string treeProblem(Reader& in, int rows, int cols) {
    std::vector<char> seen(size_t(rows), 0);
    int64_t pending = 1, leaves = 0;  // nodes still to read
    while (pending > 0) {
        Node n {};
        if (!in.read(n)) return "a tree is cut short";
        --pending;
        const bool leaf = n.child1 == 0 && n.child2 == 0;
        if (!leaf && (n.child1 == 0 || n.child2 == 0)) return "a node has one child";
        if (leaf) {
            if (n.divfeat < 0 || n.divfeat >= rows) return "a leaf names row " + std::to_string(n.divfeat);
            if (seen[size_t(n.divfeat)]++) return "a leaf names row " + std::to_string(n.divfeat) + " twice";
            ++leaves;
        } else {
            if (n.divfeat < 0 || n.divfeat >= cols || !std::isfinite(n.divval)) return "a node divides nothing";
            pending += 2;
            if (pending > rows) return "a tree has more nodes than its rows need";
        }
    }
    if (leaves != rows) return "a tree holds " + std::to_string(leaves) + " of " + std::to_string(rows) + " rows";
    return {};
}

}  // namespace

std::string kdTreeFileProblem(const std::string& path, int rows, int cols, int trees) {
    Reader in(path);
    if (!in.open()) return "cannot be read";
    Header h {};
    int32_t distance = 0, treeCount = 0;
    if (!in.read(h) || !in.read(distance) || !in.read(treeCount)) return "its header is cut short";
    if (std::strncmp(h.signature, "FLANN_INDEX", sizeof h.signature) != 0 ||
        std::strncmp(h.version, "1.6.10", sizeof h.version) != 0)
        return "not a FLANN 1.6.10 index";
    if (h.dataType != kFloat32 || h.indexType != kKdTree || distance != kL2) return "not a float KD-tree index with L2 distance";
    if (h.rows != uint64_t(rows) || h.cols != uint64_t(cols)) return "built over data of another size";
    if (treeCount != trees) return "holds " + std::to_string(treeCount) + " trees, not " + std::to_string(trees);
    for (int t = 0; t < trees; ++t)
        if (std::string p = treeProblem(in, rows, cols); !p.empty()) return p;
    if (!in.atEnd()) return "has bytes after its trees";
    return {};
}

}  // namespace heft
