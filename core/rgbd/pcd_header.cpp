#include "core/rgbd/pcd_header.h"

#include "core/error.h"

#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

namespace heft {

namespace {

constexpr size_t kMaxHeaderBytes = 1 << 20;
// LZF, PCL's compressor, encodes at most 264 repeated bytes in 3: no real block expands further.
constexpr uint64_t kMaxLzfRatio = 100;

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

uint64_t number(std::string_view w, const std::string& where) {
    uint64_t v = 0;
    auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || p != w.data() + w.size())
        throw Error(where + ": '" + std::string(w) + "' is not a non-negative integer");
    return v;
}

uint32_t le32(std::string_view b, size_t at) {
    uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;  // PCD's binary blocks are little-endian, as every machine Heft runs on
}

void requireFloat32(const PcdHeader& h, const char* name, const std::string& file) {
    const PcdField* f = h.field(name);
    if (!f) return;
    if (f->type != 'F' || f->size != 4 || f->count != 1)
        throw Error(file + ": field '" + name + "' must be one 4-byte float (TYPE F, SIZE 4, COUNT 1), not TYPE " +
                    std::string(1, f->type) + " SIZE " + std::to_string(f->size) + " COUNT " + std::to_string(f->count));
}

void requireFourBytes(const PcdHeader& h, const char* name, const std::string& file) {
    const PcdField* f = h.field(name);
    if (f && (f->size != 4 || f->count != 1 || (std::string(name) == "label" && f->type != 'U')))
        throw Error(file + ": field '" + name + "' must be one 4-byte value" +
                    (std::string(name) == "label" ? " of TYPE U" : "") + " (SIZE 4, COUNT 1)");
}

void checkAsciiBody(const PcdHeader& h, std::string_view bytes, const std::string& file) {
    size_t perLine = 0;
    for (const auto& f : h.fields) perLine += size_t(f.count);
    uint64_t lines = 0;
    size_t i = h.dataOffset;
    while (i < bytes.size() && lines < h.points) {
        size_t end = bytes.find('\n', i);
        if (end == std::string_view::npos) end = bytes.size();
        auto w = words(bytes.substr(i, end - i));
        if (!w.empty()) {
            if (w.size() != perLine)
                throw Error(file + ": point " + std::to_string(lines + 1) + " has " + std::to_string(w.size()) +
                            " values; the header's fields need " + std::to_string(perLine));
            ++lines;
        }
        i = end + 1;
    }
    if (lines < h.points)
        throw Error(file + ": the header claims " + std::to_string(h.points) + " points, the file holds " +
                    std::to_string(lines) + " (truncated?)");
}

}  // namespace

size_t PcdHeader::pointBytes() const {
    size_t n = 0;
    for (const auto& f : fields) n += size_t(f.size) * size_t(f.count);
    return n;
}

const PcdField* PcdHeader::field(std::string_view name) const {
    for (const auto& f : fields)
        if (f.name == name) return &f;
    return nullptr;
}

PcdHeader checkPcdHeader(std::string_view bytes, uint64_t fileSize, const std::string& file) {
    PcdHeader h;
    std::vector<std::string_view> sizes, types, counts;
    std::set<std::string> seen;
    bool haveWidth = false, havePoints = false;
    size_t i = 0;
    while (h.data.empty()) {
        if (i >= bytes.size() || i >= kMaxHeaderBytes)
            throw Error(file + (i == 0 ? ": is empty, not a PCD file" : ": not a PCD file (no DATA line in its header)"));
        size_t end = bytes.find('\n', i);
        if (end == std::string_view::npos) end = bytes.size();
        std::string_view line = bytes.substr(i, end - i);
        if (line.find('\0') != std::string_view::npos)
            throw Error(file + ": not a PCD file (binary bytes in its header)");
        i = end + 1;
        auto w = words(line);
        if (w.empty() || w[0][0] == '#') continue;
        std::string key(w[0]);
        std::string where = file + ": header line " + key;
        if (!seen.insert(key).second) throw Error(where + " appears twice");
        std::vector<std::string_view> rest(w.begin() + 1, w.end());
        if (key == "VERSION" || key == "VIEWPOINT") {
            continue;
        } else if (key == "FIELDS" || key == "COLUMNS") {
            for (auto n : rest) h.fields.push_back({std::string(n)});
        } else if (key == "SIZE") {
            sizes = rest;
        } else if (key == "TYPE") {
            types = rest;
        } else if (key == "COUNT") {
            counts = rest;
        } else if (key == "WIDTH" && rest.size() == 1) {
            h.width = number(rest[0], where), haveWidth = true;
        } else if (key == "HEIGHT" && rest.size() == 1) {
            h.height = number(rest[0], where);
        } else if (key == "POINTS" && rest.size() == 1) {
            h.points = number(rest[0], where), havePoints = true;
        } else if (key == "DATA" && rest.size() == 1) {
            if (rest[0] != "ascii" && rest[0] != "binary" && rest[0] != "binary_compressed")
                throw Error(where + ": '" + std::string(rest[0]) + "' is not ascii, binary or binary_compressed");
            h.data = std::string(rest[0]);
            h.dataOffset = std::min(i, bytes.size());
        } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS" || key == "DATA") {
            throw Error(where + ": takes one value");
        } else {
            throw Error(file + ": not a PCD file (header line '" + std::string(line.substr(0, 40)) + "')");
        }
    }
    // PCL's reader goes on parsing lines after DATA while they start like a header keyword (or are
    // empty or comments): such lines would redefine the fields under the data. Refuse them.
    for (size_t k = h.dataOffset; k < bytes.size() && k < h.dataOffset + 4096;) {
        size_t end = bytes.find('\n', k);
        if (end == std::string_view::npos) end = bytes.size();
        auto w = words(bytes.substr(k, end - k));
        k = end + 1;
        if (w.empty() || w[0][0] == '#') continue;
        bool keyword = false;
        for (const char* kw : {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT",
                               "POINTS", "DATA"})
            keyword = keyword || w[0].substr(0, std::strlen(kw)) == kw;
        if (keyword) throw Error(file + ": header lines follow the DATA line (PCL would read them as the header)");
        break;
    }
    if (h.fields.empty()) throw Error(file + ": the header has no FIELDS line");
    if (h.fields.size() > 256) throw Error(file + ": FIELDS names more than 256 fields");
    if (!haveWidth || !havePoints) throw Error(file + ": the header needs WIDTH and POINTS lines");
    if (sizes.size() != h.fields.size() || types.size() != h.fields.size() ||
        (!counts.empty() && counts.size() != h.fields.size()))
        throw Error(file + ": FIELDS names " + std::to_string(h.fields.size()) + " fields but SIZE has " +
                    std::to_string(sizes.size()) + ", TYPE " + std::to_string(types.size()) + " and COUNT " +
                    std::to_string(counts.size()) + " values");
    std::set<std::string> names;
    for (size_t k = 0; k < h.fields.size(); ++k) {
        PcdField& f = h.fields[k];
        std::string where = file + ": field '" + f.name + "'";
        if (f.name != "_" && !names.insert(f.name).second) throw Error(where + " appears twice");
        uint64_t size = number(sizes[k], where + " SIZE");
        if (size != 1 && size != 2 && size != 4 && size != 8) throw Error(where + ": SIZE must be 1, 2, 4 or 8");
        f.size = int(size);
        if (types[k].size() != 1 || std::string_view("IUF").find(types[k][0]) == std::string_view::npos)
            throw Error(where + ": TYPE must be I, U or F, not '" + std::string(types[k]) + "'");
        f.type = types[k][0];
        if (f.type == 'F' && f.size < 4) throw Error(where + ": a float (TYPE F) has SIZE 4 or 8");
        uint64_t count = counts.empty() ? 1 : number(counts[k], where + " COUNT");
        if (count < 1 || count > 4096) throw Error(where + ": COUNT must be 1 to 4096");
        f.count = int(count);
    }
    for (const char* c : {"x", "y", "z"})
        if (!h.field(c)) throw Error(file + ": has no '" + c + "' field");
    for (const char* c : {"x", "y", "z"}) requireFloat32(h, c, file);
    for (const char* c : {"rgb", "rgba", "label"}) requireFourBytes(h, c, file);
    if (h.points == 0) throw Error(file + ": holds no points (POINTS 0)");
    if (h.points > kMaxPcdPoints)
        throw Error(file + ": POINTS " + std::to_string(h.points) + " is more than Heft reads (" +
                    std::to_string(kMaxPcdPoints) + ")");
    if (h.height == 0 || h.width == 0 || h.width > kMaxPcdPoints || h.height > kMaxPcdPoints ||
        h.width * h.height != h.points)
        throw Error(file + ": WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
                    ") is not POINTS (" + std::to_string(h.points) + ")");
    const uint64_t dataBytes = h.points * h.pointBytes();
    const uint64_t left = fileSize > h.dataOffset ? fileSize - h.dataOffset : 0;
    if (h.data == "binary" && left < dataBytes)
        throw Error(file + ": binary data of " + std::to_string(h.points) + " points needs " + std::to_string(dataBytes) +
                    " bytes; the file holds " + std::to_string(left) + " (truncated?)");
    if (h.data == "binary_compressed") {
        if (left < 8 || bytes.size() < h.dataOffset + 8)
            throw Error(file + ": the compressed block's sizes are missing (truncated?)");
        uint64_t compressed = le32(bytes, h.dataOffset), uncompressed = le32(bytes, h.dataOffset + 4);
        if (compressed == 0 || compressed > left - 8)
            throw Error(file + ": the compressed block claims " + std::to_string(compressed) + " bytes; the file holds " +
                        std::to_string(left - 8) + " (truncated or corrupt)");
        if (uncompressed != dataBytes)
            throw Error(file + ": the compressed block unpacks to " + std::to_string(uncompressed) + " bytes; " +
                        std::to_string(h.points) + " points of " + std::to_string(h.pointBytes()) + " bytes need " +
                        std::to_string(dataBytes));
        if (uncompressed > compressed * kMaxLzfRatio)
            throw Error(file + ": the compressed block claims " + std::to_string(uncompressed) + " bytes from " +
                        std::to_string(compressed) + " (no LZF block expands that much: corrupt)");
    }
    if (h.data == "ascii") checkAsciiBody(h, bytes, file);
    return h;
}

PcdHeader checkPcdFile(const std::string& path) {
    std::error_code ec;
    auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) throw Error(path + ": no such file");
    if (!std::filesystem::is_regular_file(st)) throw Error(path + ": is not a regular file (a folder or a device?)");
    uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(path + ": cannot read its size (" + ec.message() + ")");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot be opened");
    std::string bytes(size_t(std::min<uint64_t>(size, kMaxHeaderBytes + 8)), '\0');
    in.read(bytes.data(), std::streamsize(bytes.size()));
    bytes.resize(size_t(in.gcount()));
    // An ASCII cloud's points are checked line by line: read it all (PCL reads it all anyway).
    if (auto d = bytes.find("DATA ascii"); d != std::string::npos && size > bytes.size()) {
        size_t have = bytes.size();
        bytes.resize(size_t(size));
        in.read(bytes.data() + have, std::streamsize(size - have));
        bytes.resize(have + size_t(in.gcount()));
    }
    return checkPcdHeader(bytes, size, path);
}

}  // namespace heft
