#pragma once
// 64-bit FNV-1a over 8-byte words (then the tail bytes): fast enough for a gigabyte, and any
// change of a value or of the length changes it. For files Heft writes and checks itself (the
// recognizer's index files), not against an adversary.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace heft {

class Checksum {
public:
    void add(const void* data, size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        const size_t words = n / 8;
        for (size_t i = 0; i < words; ++i) {
            uint64_t w;
            std::memcpy(&w, p + 8 * i, 8);
            h_ = (h_ ^ w) * kPrime;
        }
        for (size_t i = words * 8; i < n; ++i) h_ = (h_ ^ p[i]) * kPrime;
        length_ += n;
    }
    uint64_t value() const { return (h_ ^ length_) * kPrime; }

    static uint64_t of(const void* data, size_t n) {
        Checksum c;
        c.add(data, n);
        return c.value();
    }

private:
    static constexpr uint64_t kPrime = 0x100000001b3ull;
    uint64_t h_ = 0xcbf29ce484222325ull, length_ = 0;
};

}  // namespace heft
