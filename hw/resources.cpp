#include "hw/resources.h"

#include "core/error.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace fs = std::filesystem;

namespace heft::hw {

std::string resourcePath(const std::string& relative) {
    std::vector<fs::path> roots;
    if (const char* env = std::getenv("HEFT_RESOURCES")) roots.emplace_back(env);
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) roots.push_back(exe.parent_path().parent_path() / "share" / "heft");
    roots.emplace_back(HEFT_SOURCE_RESOURCES);
    for (const auto& root : roots)
        if (fs::exists(root / relative)) return (root / relative).string();
    std::string tried;
    for (const auto& r : roots) tried += " " + r.string();
    throw Error("resource '" + relative + "' not found (looked in:" + tried + ")");
}

}  // namespace heft::hw
