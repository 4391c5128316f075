#include "core/recog/index_file.h"

#include "core/io/atomic_file.h"

#include <nlohmann/json.hpp>
#include <opencv2/flann.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace heft {

namespace {

// 64-bit FNV-1a over 8-byte words (then the tail bytes): fast enough for a gigabyte, and any
// change of a value or of the length changes it.
class Checksum {
public:
    void add(const unsigned char* p, size_t n) {
        size_t words = n / 8;
        for (size_t i = 0; i < words; ++i) {
            uint64_t w;
            std::memcpy(&w, p + 8 * i, 8);
            h_ = (h_ ^ w) * kPrime;
        }
        for (size_t i = words * 8; i < n; ++i) h_ = (h_ ^ p[i]) * kPrime;
        length_ += n;
    }
    uint64_t value() const { return (h_ ^ length_) * kPrime; }

private:
    static constexpr uint64_t kPrime = 0x100000001b3ull;
    uint64_t h_ = 0xcbf29ce484222325ull, length_ = 0;
};

bool checksumOfFile(const std::string& path, uint64_t& out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    Checksum c;
    std::vector<char> buffer(1 << 20);
    while (in) {
        in.read(buffer.data(), std::streamsize(buffer.size()));
        c.add(reinterpret_cast<const unsigned char*>(buffer.data()), size_t(in.gcount()));
    }
    if (in.bad()) return false;
    out = c.value();
    return true;
}

std::string keyPath(const IndexFile& f) { return f.path + ".json"; }

nlohmann::json keyJson(const IndexKey& k, uint64_t fileChecksum) {
    // Checksums as text: JSON numbers lose 64-bit integers in other readers.
    return {{"format", "heft-flann-index/1"}, {"database_revision", k.revision}, {"rows", k.rows}, {"cols", k.cols},
            {"data_checksum", std::to_string(k.dataChecksum)}, {"trees", k.trees}, {"seed", std::to_string(k.seed)},
            {"file_checksum", std::to_string(fileChecksum)}};
}

}  // namespace

IndexFile indexFileBeside(const std::string& databasePath, int64_t revision) { return {databasePath + ".flann", revision}; }

uint64_t checksumOf(const cv::Mat& data) {
    Checksum c;
    if (data.isContinuous()) c.add(data.ptr(), data.total() * data.elemSize());
    else
        for (int r = 0; r < data.rows; ++r) c.add(data.ptr(r), size_t(data.cols) * data.elemSize());
    return c.value();
}

std::unique_ptr<cv::flann::Index> loadIndexFile(const IndexFile& file, const IndexKey& key, const cv::Mat& data) {
    try {
        std::ifstream in(keyPath(file));
        if (!in) return nullptr;
        nlohmann::json stored = nlohmann::json::parse(in, nullptr, false);
        if (stored.is_discarded() || !stored.is_object() || !stored.contains("file_checksum")) return nullptr;
        uint64_t fileChecksum = 0;
        if (!checksumOfFile(file.path, fileChecksum)) return nullptr;
        if (stored != keyJson(key, fileChecksum)) return nullptr;  // stale, other parameters, or altered
        auto index = std::make_unique<cv::flann::Index>();
        if (!index->load(data, file.path)) return nullptr;
        return index;
    } catch (const std::exception&) {
        return nullptr;  // FLANN refused the file: build anew
    }
}

bool saveIndexFile(cv::flann::Index& index, const IndexFile& file, const IndexKey& key) {
    const std::string temporary = file.path + ".tmp-" + std::to_string(::getpid());
    std::error_code ec;
    try {
        index.save(temporary);
        uint64_t fileChecksum = 0;
        if (!checksumOfFile(temporary, fileChecksum)) throw std::runtime_error("unreadable");
        std::filesystem::rename(temporary, file.path);
        writeFileAtomically(keyPath(file), keyJson(key, fileChecksum).dump(1) + "\n");
        return true;
    } catch (const std::exception&) {
        std::filesystem::remove(temporary, ec);
        return false;
    }
}

}  // namespace heft
