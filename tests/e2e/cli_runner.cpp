#include "cli_runner.h"

#include "../support/scratch.h"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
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

namespace {

CliResult runShell(const std::filesystem::path& dir, const std::string& cmd) {
    int status = std::system(cmd.c_str());
    CliResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(dir / "out");
    r.err = slurp(dir / "err");
    std::filesystem::remove_all(dir);
    return r;
}

std::string heftCommand(const std::vector<std::string>& args, const std::filesystem::path& dir) {
    std::string cmd = quote(HEFT_EXECUTABLE);
    for (const auto& a : args) {
        cmd += ' ';  // not " " + quote(a): GCC 12 warns falsely on that (-Wrestrict, bug 105329)
        cmd += quote(a);
    }
    return cmd + " > " + quote((dir / "out").string()) + " 2> " + quote((dir / "err").string()) + " < /dev/null";
}

}  // namespace

CliResult runHeft(const std::vector<std::string>& args) {
    auto dir = scratch("cli");
    return runShell(dir, heftCommand(args, dir));
}

CliResult runHeftInterrupted(const std::vector<std::string>& args, double seconds, const std::string& signal) {
    auto dir = scratch("cli");
    std::string cmd = "sh -c " + quote("(exec " + heftCommand(args, dir) + ") & p=$!; sleep " + std::to_string(seconds) +
                                       "; kill -" + signal + " $p; wait $p");
    return runShell(dir, cmd);
}

CliResult runHeftKilledAfter(const std::vector<std::string>& args, const std::string& text, int count,
                             const std::string& signal) {
    auto dir = scratch("cli");
    std::string err = quote((dir / "err").string());
    // Polls stderr: the kill follows the count-th line holding `text` by at most a poll interval,
    // however loaded the machine (a delay in seconds would land at a different moment under load).
    std::string cmd = "sh -c " + quote("(exec " + heftCommand(args, dir) + ") & p=$!; " +
                                       "while kill -0 $p 2>/dev/null && [ \"$(grep -c -F " + quote(text) + " " + err +
                                       " 2>/dev/null)\" -lt " + std::to_string(count) + " ]; do sleep 0.01; done; " +
                                       "kill -" + signal + " $p 2>/dev/null; wait $p");
    return runShell(dir, cmd);
}

CliResult runInXvfb(const std::string& screen, const std::vector<std::string>& args,
                    const std::filesystem::path& configHome) {
    auto dir = scratch("cli");
    std::string cmd = "XDG_CONFIG_HOME=" + quote(configHome.string()) + " " + quote(HEFT_WITH_XVFB) + " " + quote(screen) +
                      " " + heftCommand(args, dir);
    return runShell(dir, cmd);
}

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json readJson(const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

std::filesystem::path scratch(const std::string& name) {
    return ScratchFolders::instance().make("heft-e2e-", name);
}

std::filesystem::path shared(const std::string& relative) { return std::filesystem::path(HEFT_SHARED_DATA) / relative; }

}  // namespace heft::test
