#pragma once
// Output files that never lie: the bytes go to a temporary in the target's folder, are flushed
// and synced, and only then renamed over the target. A write error (a full disk, a file-size
// limit) throws heft::Error naming the path and leaves the old file as it was and no temporary.
// A symlink is written through (its target is replaced, the link stays); a target that is not a
// regular file (a device such as /dev/full, a FIFO, a folder) is refused.
#include <sstream>
#include <string>
#include <string_view>

namespace heft {

void writeFileAtomically(const std::string& path, std::string_view bytes);

// Throws heft::Error naming the path when it could not be written (its folder missing or not
// writable, a device or a folder in its place): checked before long work, nothing is created.
void checkWritable(const std::string& path);

// Text built up during a run (a CSV of rows) and written whole at commit(); until then the old
// file is untouched. The constructor checks the path, so a bad one fails before the work.
class AtomicTextFile {
public:
    explicit AtomicTextFile(std::string path) : path_(std::move(path)) { checkWritable(path_); }
    std::ostream& stream() { return buffer_; }
    void commit() { writeFileAtomically(path_, buffer_.str()); }

private:
    std::string path_;
    std::ostringstream buffer_;
};

}  // namespace heft
