#pragma once
// `heft sim-serve` (the built executable) as its own process in a scratch folder of the test's.
#include "cli_runner.h"
#include "hw/sim/sim_serve_process.h"

#include <atomic>
#include <string>
#include <vector>

namespace heft::test {

class SimServeProcess : public hw::sim::SimServeProcess {
public:
    explicit SimServeProcess(const std::vector<std::string>& options = {})
        : hw::sim::SimServeProcess(HEFT_EXECUTABLE, scratch("sim-serve-" + std::to_string(serial()++)), options) {}
    bool ready() const { return !arm.empty() && !camera.empty(); }

private:
    static std::atomic<int>& serial() {
        static std::atomic<int> n{0};
        return n;
    }
};

}  // namespace heft::test
