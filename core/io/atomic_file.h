#pragma once
// Output files that never lie: the bytes go to a temporary in the target's folder, are flushed
// and synced, and only then renamed over the target. A write error (a full disk, a file-size
// limit) throws heft::Error naming the path and leaves the old file as it was and no temporary.
// A symlink is written through (its target is replaced, the link stays); a target that is not a
// regular file (a device such as /dev/full, a FIFO, a folder) is refused.
#include <string>
#include <string_view>

namespace heft {

void writeFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace heft
