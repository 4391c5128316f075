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
// Starts heft and sends it a signal once its stderr holds `count` lines containing `text` (a
// progress line), or when it ends by itself first.
CliResult runHeftKilledAfter(const std::vector<std::string>& args, const std::string& text, int count,
                             const std::string& signal = "KILL");
// Runs `heft ARGS` in a fresh Xvfb screen ("1280x800") with its settings under configHome.
CliResult runInXvfb(const std::string& screen, const std::vector<std::string>& args,
                    const std::filesystem::path& configHome);
nlohmann::json readJson(const std::filesystem::path& p);
std::string readText(const std::filesystem::path& p);  // the whole file (empty when absent)
std::filesystem::path scratch(const std::string& name);
std::filesystem::path shared(const std::string& relative);

}  // namespace heft::test

#define HEFT_SKIP_WITHOUT(rel)                                                                          \
    do {                                                                                                \
        if (!std::filesystem::exists(heft::test::shared(rel)))                                          \
            GTEST_SKIP() << "shared data " << heft::test::shared(rel) << " is absent";                  \
    } while (0)
