#pragma once
// A file mapped read-only into memory: its pages are read when touched and shared with every
// other process that maps it (the recognizer's feature store, issue 44), nothing copied. Only a
// regular file is mapped: a FIFO, a device or a folder in its place is refused, never read.
#include <cstddef>
#include <memory>
#include <string>

namespace heft {

class MappedFile {
public:
    // Null when `path` is absent, not a regular file, empty or cannot be mapped.
    static std::shared_ptr<const MappedFile> open(const std::string& path);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    const unsigned char* data() const { return data_; }
    size_t size() const { return size_; }

private:
    MappedFile(const unsigned char* data, size_t size) : data_(data), size_(size) {}
    const unsigned char* data_;
    size_t size_;
};

}  // namespace heft
