#pragma once
// A fuzz harness is one function: libFuzzer's entry point. It feeds the bytes to one of Heft's
// parsers as a user's file or a peer's line would reach it. heft::Error is the right answer to bad
// input; anything else escaping (another exception, a crash, a hang, a leak) is a finding.
#include "core/error.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>


extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace heft::fuzz {

// A folder of this process's own for the files a harness writes (removed at exit).
inline const std::filesystem::path& scratch() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("heft-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("heft-fuzz-" + std::to_string(::getpid())), ec);
        });
        return d;
    }();
    return dir;
}

inline std::string writeInput(const std::string& name, std::string_view bytes) {
    auto p = scratch() / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
    return p.string();
}

// Runs `parse`; a heft::Error is a clean refusal, and its message must name what was refused.
template <class F>
void expectCleanRefusal(F&& parse, const std::string& mustName) {
    try {
        parse();
    } catch (const heft::Error& e) {
        if (!mustName.empty() && std::string_view(e.what()).find(mustName) == std::string_view::npos) {
            std::fprintf(stderr, "refusal does not name %s: %s\n", mustName.c_str(), e.what());
            std::abort();
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "a bare library error escaped: %s\n", e.what());
        std::abort();
    }
}

}  // namespace heft::fuzz
