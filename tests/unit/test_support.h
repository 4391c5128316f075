#pragma once
// Small helpers shared by the unit tests.
#include "../support/scratch.h"
#include "core/error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

namespace heft::test {

inline std::filesystem::path sharedData(const std::string& relative) {
    return std::filesystem::path(HEFT_SHARED_DATA) / relative;
}

// A fresh, empty folder under the system temp directory, removed when the test process ends.
inline std::filesystem::path scratchDir(const std::string& name) {
    return ScratchFolders::instance().make("heft-test-", name);
}

// What f throws as heft::Error (empty when it throws nothing).
inline std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

inline void writeText(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

// NAME.heftdb in `dir`, with no database (nor its -wal and -shm) there yet.
inline std::filesystem::path freshDatabasePath(const std::filesystem::path& dir, const std::string& name) {
    std::filesystem::path p = dir / (name + ".heftdb");
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
    return p;
}

inline std::string fileBytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace heft::test

#define HEFT_REQUIRE_SHARED(rel)                                                           \
    do {                                                                                   \
        if (!std::filesystem::exists(heft::test::sharedData(rel)))                         \
            GTEST_SKIP() << "shared data " << heft::test::sharedData(rel) << " is absent"; \
    } while (0)
