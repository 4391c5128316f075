#pragma once
// `heft sim-serve` as its own process for the life of the object, on free ports: the specs it
// prints (arm:, camera:, calib:, truth:) and its log; stopped with SIGTERM at the end, and its
// exit status kept (a clean stop is 0).
#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace heft::test {

class SimServeProcess {
public:
    explicit SimServeProcess(const std::vector<std::string>& options = {});
    ~SimServeProcess();
    SimServeProcess(const SimServeProcess&) = delete;
    SimServeProcess& operator=(const SimServeProcess&) = delete;
    bool ready() const { return !arm.empty() && !camera.empty(); }
    std::string log() const;     // stderr: the arm server's events, the frame counts at the end
    std::string output() const;  // stdout
    int stop();                  // SIGTERM, then its exit status (-1: killed by a signal)
    std::string arm, camera, calib, truth;

private:
    pid_t pid_ = -1;
    int status_ = -1;
    std::filesystem::path dir_;
};

}  // namespace heft::test
