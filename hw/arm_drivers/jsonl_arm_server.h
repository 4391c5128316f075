#pragma once
// The arm side of the JSON-lines protocol, serving the simulated arm: the reference
// implementation of docs/arm-protocol.md (an adapter for a real arm starts from it) and the arm
// `heft arm-server` offers for trying the driver, the GUI's arm panel and the CLI without hardware.
// It stops the arm when the client's heartbeats stop for the watchdog time or the client leaves.
#include "hw/arm_drivers/driver_params.h"
#include "hw/net/tcp_socket.h"

#include <atomic>
#include <functional>
#include <string>

namespace heft::hw {

class JsonLinesArmServer {
public:
    // Listens on address:port (port 0: a free one). Heft's defaults listen on loopback only.
    JsonLinesArmServer(const std::string& address, int port, DriverParams params, double stateRate_hz = 50);
    int port() const { return listener_.port(); }
    // Serves clients one after another until `stop` becomes true. `log` receives one line per event.
    void run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log);

private:
    net::TcpListener listener_;
    DriverParams params_;
    double stateRate_hz_;
};

}  // namespace heft::hw
