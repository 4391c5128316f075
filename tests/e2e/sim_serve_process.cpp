#include "sim_serve_process.h"

#include "cli_runner.h"

#include <csignal>
#include <fstream>
#include <sstream>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace heft::test {

namespace {
std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
std::string quoted(const std::string& s) { return "'" + s + "'"; }
}  // namespace

SimServeProcess::SimServeProcess(const std::vector<std::string>& options) {
    static int serial = 0;
    dir_ = scratch("sim-serve-" + std::to_string(::getpid()) + "-" + std::to_string(serial++));
    std::string cmd = "exec " + quoted(HEFT_EXECUTABLE) + " sim-serve --calib-out " + quoted((dir_ / "calib.yml").string());
    for (const auto& o : options) cmd += " " + quoted(o);
    cmd += " > " + quoted((dir_ / "out.txt").string()) + " 2> " + quoted((dir_ / "err.txt").string());
    const char* argv[] = {"sh", "-c", cmd.c_str(), nullptr};
    posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ);
    for (int i = 0; i < 200 && output().find("truth:") == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::istringstream lines(output());
    for (std::string line; std::getline(lines, line);) {
        auto value = [&](const std::string& key) { return line.rfind(key, 0) == 0 ? line.substr(key.size()) : std::string(); };
        if (auto v = value("arm: "); !v.empty()) arm = v;
        if (auto v = value("camera: "); !v.empty()) camera = v;
        if (auto v = value("calib: "); !v.empty()) calib = v;
        if (auto v = value("truth: "); !v.empty()) truth = v;
    }
}

SimServeProcess::~SimServeProcess() { stop(); }

std::string SimServeProcess::log() const { return slurp(dir_ / "err.txt"); }
std::string SimServeProcess::output() const { return slurp(dir_ / "out.txt"); }

int SimServeProcess::stop() {
    if (pid_ > 0) {
        ::kill(pid_, SIGTERM);
        int status = 0;
        ::waitpid(pid_, &status, 0);
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        pid_ = -1;
    }
    return status_;
}

}  // namespace heft::test
