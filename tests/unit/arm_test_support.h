#pragma once
// What the arm driver tests share: driver timing fast enough for a test, and waiting for a condition.
#include "hw/arm_drivers/driver_params.h"
#include "hw/arm_drivers/jsonl_arm_server.h"

#include <atomic>

#include <chrono>
#include <functional>
#include <thread>

namespace heft::test {

inline hw::DriverParams fastDriverParams() {
    hw::DriverParams p;
    p.heartbeat_s = 0.02;
    p.watchdog_s = 0.2;
    p.connect_timeout_s = 1.0;
    p.client_idle_s = 0.5;
    return p;
}

inline bool waitUntil(const std::function<bool()>& f, double seconds) {
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (f()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return f();
}

// The simulated arm served over heft-arm/1 on a free loopback port, on its own thread, for as
// long as this object lives.
struct ServedArm {
    explicit ServedArm(hw::DriverParams p = fastDriverParams()) : server("127.0.0.1", 0, p) {
        thread = std::thread([this] { server.run(stop, [](const std::string&) {}); });
    }
    ~ServedArm() {
        stop = true;
        thread.join();
    }
    hw::JsonLinesArmServer server;
    std::atomic<bool> stop{false};
    std::thread thread;
};

}  // namespace heft::test
