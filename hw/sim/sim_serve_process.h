#pragma once
// `heft sim-serve` as a process of its own, for the life of the object: started on free ports,
// its specs read from the lines it prints (arm:, camera:, calib:, truth:), stopped with SIGTERM at
// the end (a clean stop exits 0). `heft experiment live` and the tests run the network rig so.
#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace heft::hw::sim {

class SimServeProcess {
public:
    // heft: the executable; dir: where its calibration and logs go (created). Throws heft::Error
    // with its log when it does not come up within timeout_s.
    SimServeProcess(const std::string& heft, const std::filesystem::path& dir, const std::vector<std::string>& options,
                    double timeout_s = 20);
    ~SimServeProcess();
    SimServeProcess(const SimServeProcess&) = delete;
    SimServeProcess& operator=(const SimServeProcess&) = delete;
    std::string log() const;     // stderr: the arm server's events, the frame counts at the end
    std::string output() const;  // stdout
    int stop();                  // SIGTERM, then its exit status (-1: ended by a signal)
    std::string arm, camera, calib, truth;

private:
    pid_t pid_ = -1;
    int status_ = -1;
    std::filesystem::path dir_;
};

}  // namespace heft::hw::sim
