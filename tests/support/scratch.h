#pragma once
// Fresh scratch folders under the system temp directory, removed when the test process ends
// (CTest runs each test in its own process). They are kept, and their paths printed, when a test
// failed or HEFT_KEEP_TEST_FILES is set, so a failure can be looked at afterwards.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <random>
#include <string>
#include <vector>

namespace heft::test {

class ScratchFolders {
public:
    static ScratchFolders& instance() {
        static ScratchFolders folders;
        return folders;
    }
    std::filesystem::path make(const std::string& prefix, const std::string& name) {
        std::lock_guard lock(mutex_);
        std::filesystem::path dir;
        do dir = std::filesystem::temp_directory_path() / (prefix + name + "-" + std::to_string(rng_()));
        while (std::filesystem::exists(dir));
        std::filesystem::create_directories(dir);
        made_.push_back(dir);
        return dir;
    }
    ~ScratchFolders() {
        const auto* unit = ::testing::UnitTest::GetInstance();
        bool keep = std::getenv("HEFT_KEEP_TEST_FILES") || (unit && unit->Failed());
        for (const auto& dir : made_) {
            std::error_code ec;
            if (keep)
                std::fprintf(stderr, "kept test files: %s\n", dir.string().c_str());
            else
                std::filesystem::remove_all(dir, ec);
        }
    }

private:
    ScratchFolders() : rng_(std::random_device{}()) {}
    std::mutex mutex_;
    std::mt19937 rng_;
    std::vector<std::filesystem::path> made_;
};

}  // namespace heft::test
