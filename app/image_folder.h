#pragma once
// The images of a folder, for the commands that take --images DIR (recognize, learn-image).
#include <filesystem>
#include <string>
#include <vector>

namespace heft::app {

// An entry of a folder that is not used, and why (said on stderr and in the JSON).
struct SkippedEntry {
    std::string file, reason;
};

// Every image file of a folder, by name; every other entry in `skipped`. Throws heft::Error when
// `dir` is not a folder or holds no image at all.
std::vector<std::filesystem::path> imagesIn(const std::string& dir, std::vector<SkippedEntry>& skipped);

}  // namespace heft::app
