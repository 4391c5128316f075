// The recognizer's index beside a database (DB.flann and DB.flann.json, core/recog/index_file.h)
// as a user's folder may hold it: a key file of any content; an index file cut short or with
// bytes changed under the right key; and such a file under a key forged to match it, so that
// FLANN's own reader sees it. The first byte picks which; loadIndexFile must answer with an
// index that searches like the real one, or with nothing (a rebuild), never crash or hang.
#include "core/recog/index_file.h"
#include "fuzz_target.h"

#include <nlohmann/json.hpp>
#include <opencv2/flann.hpp>

#include <cstring>
#include <random>
#include <vector>

namespace {

struct Built {
    cv::Mat data;
    heft::IndexKey key;
    heft::IndexFile file;
    std::string indexBytes, keyText;
};

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// 3000 random descriptors (above FLANN's exact-search size), indexed once with two KD-trees.
const Built& built() {
    static const Built b = [] {
        Built out;
        out.data.create(3000, 128, CV_32F);
        cv::RNG rng(17);
        rng.fill(out.data, cv::RNG::UNIFORM, 0, 100);
        out.key = {7, out.data.rows, out.data.cols, heft::checksumOf(out.data), 2, 1};
        out.file = heft::indexFileBeside((heft::fuzz::scratch() / "objects.heftdb").string(), 7);
        cv::flann::Index index(out.data, cv::flann::KDTreeIndexParams(2), cvflann::FLANN_DIST_L2);
        if (!heft::saveIndexFile(index, out.file, out.key)) std::abort();
        out.indexBytes = slurp(out.file.path);
        out.keyText = slurp(out.file.path + ".json");
        return out;
    }();
    return b;
}

void write(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
}

// The payload as edits of the real index: a 4-byte length to cut it to, then (4-byte offset, byte) pairs.
std::string edited(const std::string& original, const uint8_t* p, size_t n) {
    std::string out = original;
    auto word = [&](size_t at) { uint32_t w = 0; std::memcpy(&w, p + at, 4); return w; };
    size_t at = 0;
    if (n >= 4) {
        out.resize(std::min<size_t>(out.size(), word(0) % (out.size() + 1)));
        at = 4;
    }
    for (; at + 5 <= n && !out.empty(); at += 5) out[word(at) % out.size()] = char(p[at + 4]);
    return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const Built& b = built();
    const int mode = size ? data[0] % 3 : 0;
    const uint8_t* payload = size ? data + 1 : data;
    const size_t n = size ? size - 1 : 0;
    std::string index = b.indexBytes, key = b.keyText;
    if (mode == 0) key.assign(reinterpret_cast<const char*>(payload), n);
    else index = edited(b.indexBytes, payload, n);
    if (mode == 2) {  // the key forged to match the edited file: FLANN's reader is what stands
        nlohmann::json k = nlohmann::json::parse(b.keyText);
        const cv::Mat bytes(1, int(index.size()), CV_8U, index.data());
        k["file_checksum"] = std::to_string(heft::checksumOf(bytes));
        key = k.dump(1) + "\n";
    }
    write(b.file.path, index);
    write(b.file.path + ".json", key);
    heft::fuzz::expectCleanRefusal(
        [&] {
            auto loaded = heft::loadIndexFile(b.file, b.key, b.data);
            if (!loaded) return;
            // Returned only if it answers as the real one does: a probed row (row 0 is one) finds itself.
            cv::Mat indices, distances;
            loaded->knnSearch(b.data.row(0), indices, distances, 1, cv::flann::SearchParams(32));
            if (indices.at<int>(0) != 0) std::abort();
        },
        "");
    return 0;
}
