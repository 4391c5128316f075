#include "app/heft_full.h"

#include "core/error.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

namespace heft::app {

namespace {

std::vector<char*> processArguments;

}  // namespace

void rememberProcessArguments(int argc, char** argv) { processArguments.assign(argv, argv + argc); }

std::string heftFullPath() {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec && fs::exists(exe.parent_path() / "heft-full")) return (exe.parent_path() / "heft-full").string();
    return HEFT_FULL_INSTALLED;
}

int runInHeftFull(int, char**) {
    if (processArguments.empty()) throw Error("internal: the command line was not kept before handing it to heft-full");
    const std::string path = heftFullPath();
    std::vector<char*> argv = processArguments;
    argv.push_back(nullptr);
    std::fflush(stdout), std::fflush(stderr);
    ::execv(path.c_str(), argv.data());
    throw Error("this command is in heft-full (the window, RGB-D and the libraries' versions), which could not be run: " +
                path + ": " + std::strerror(errno) + " (reinstall Heft, or build the heft-full target)");
}

}  // namespace heft::app
