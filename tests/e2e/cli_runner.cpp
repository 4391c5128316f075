#include "cli_runner.h"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace heft::test {

namespace {
std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}
std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
}  // namespace

CliResult runHeft(const std::vector<std::string>& args) {
    auto dir = scratch("cli");
    std::string cmd = quote(HEFT_EXECUTABLE);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " > " + quote((dir / "out").string()) + " 2> " + quote((dir / "err").string()) + " < /dev/null";
    int status = std::system(cmd.c_str());
    CliResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(dir / "out");
    r.err = slurp(dir / "err");
    std::filesystem::remove_all(dir);
    return r;
}

nlohmann::json readJson(const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

std::filesystem::path scratch(const std::string& name) {
    static std::mt19937 rng(std::random_device{}());
    auto dir = std::filesystem::temp_directory_path() / ("heft-e2e-" + name + "-" + std::to_string(rng()));
    std::filesystem::create_directories(dir);
    return dir;
}

std::filesystem::path shared(const std::string& relative) { return std::filesystem::path(HEFT_SHARED_DATA) / relative; }

}  // namespace heft::test
