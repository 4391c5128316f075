#include "hw/resources.h"

#include "core/error.h"

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace heft::hw {

namespace {

bool isInside(const fs::path& path, const fs::path& dir) {
    auto rel = path.lexically_relative(dir);
    return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::vector<std::string> resourceRoots() {
    std::vector<std::string> roots;
    if (const char* env = std::getenv("HEFT_RESOURCES"); env && *env) roots.emplace_back(env);
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return roots;
    roots.push_back((exe.parent_path().parent_path() / "share" / "heft").string());
    if (isInside(exe, fs::path(HEFT_BUILD_DIR))) roots.emplace_back(HEFT_SOURCE_RESOURCES);
    return roots;
}

std::string resourcePath(const std::string& relative) {
    auto roots = resourceRoots();
    for (const auto& root : roots)
        if (fs::exists(fs::path(root) / relative)) return (fs::path(root) / relative).string();
    std::string tried;
    for (const auto& r : roots) tried += " " + r;
    throw Error("resource '" + relative + "' not found (looked in:" + tried + "; set HEFT_RESOURCES to the folder)");
}

}  // namespace heft::hw
