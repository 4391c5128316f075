#pragma once
// Runs the real `heft` executable, as a user would, and captures what it says.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace heft::test {

struct CliResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};

CliResult runHeft(const std::vector<std::string>& args);
// Starts heft, sends it a signal (INT, KILL, ...) after `seconds`, and waits for it to end.
CliResult runHeftInterrupted(const std::vector<std::string>& args, double seconds, const std::string& signal = "INT");
nlohmann::json readJson(const std::filesystem::path& p);
std::filesystem::path scratch(const std::string& name);
std::filesystem::path shared(const std::string& relative);

}  // namespace heft::test

#define HEFT_SKIP_WITHOUT(rel)                                                                          \
    do {                                                                                                \
        if (!std::filesystem::exists(heft::test::shared(rel)))                                          \
            GTEST_SKIP() << "shared data " << heft::test::shared(rel) << " is absent";                  \
    } while (0)
