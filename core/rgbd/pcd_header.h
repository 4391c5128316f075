#pragma once
// Heft's own check of a PCD file's header, run before PCL's reader sees the file: PCL trusts the
// header (a truncated one crashes it, a folder loops it forever, a claimed 4 GB compressed size is
// allocated). Pure C++, no PCL: the fuzz harness and the tests call it on bytes.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace heft {

struct PcdField {
    std::string name;
    int size = 0;     // bytes per element: 1, 2, 4 or 8
    char type = 0;    // I (signed), U (unsigned) or F (float)
    int count = 1;    // elements
};

struct PcdHeader {
    std::vector<PcdField> fields;
    uint64_t width = 0, height = 1, points = 0;
    std::string data;          // ascii, binary or binary_compressed
    size_t dataOffset = 0;     // first byte after the DATA line
    size_t pointBytes() const;  // sum of size x count
    const PcdField* field(std::string_view name) const;
};

// Largest cloud Heft reads: a 50 Mpx organised cloud, with room.
constexpr uint64_t kMaxPcdPoints = 100'000'000;

// Parses and checks the header of `bytes` (the whole file, or at least its header and, for binary
// data, enough to see the sizes). `fileSize` is the file's length. Throws heft::Error starting
// with `name`: no header, a missing or unknown line, fields/sizes/types/counts that disagree, x/y/z
// not 4-byte floats, WIDTH x HEIGHT != POINTS, more data claimed than the file holds, a compressed
// block whose sizes are impossible.
PcdHeader checkPcdHeader(std::string_view bytes, uint64_t fileSize, const std::string& name);

// Reads the file's start (regular files only: a folder, a device or a FIFO is refused) and checks it.
PcdHeader checkPcdFile(const std::string& path);

}  // namespace heft
