#include "hw/sim/sim_serve_process.h"

#include "core/error.h"

#include <csignal>
#include <fcntl.h>
#include <chrono>
#include <fstream>
#include <sstream>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace heft::hw::sim {

namespace {
std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

SimServeProcess::SimServeProcess(const std::string& heft, const std::filesystem::path& dir,
                                 const std::vector<std::string>& options, double timeout_s)
    : dir_(dir) {
    std::filesystem::create_directories(dir_);
    std::vector<std::string> args = {heft, "sim-serve", "--calib-out", (dir_ / "calib.yml").string()};
    args.insert(args.end(), options.begin(), options.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, (dir_ / "out.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, (dir_ / "err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int e = posix_spawn(&pid_, heft.c_str(), &files, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    if (e != 0) throw Error("cannot start " + heft + " sim-serve");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (output().find("truth:") == std::string::npos) {
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) == pid_) {
            pid_ = -1;
            throw Error("heft sim-serve ended before it served: " + log());
        }
        if (std::chrono::steady_clock::now() > deadline) {
            stop();
            throw Error("heft sim-serve did not come up within " + std::to_string(int(timeout_s)) + " s: " + log());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
    }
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

}  // namespace heft::hw::sim
