#pragma once
// The arm side of the JSON-lines protocol, serving the simulated arm: the reference
// implementation of docs/arm-protocol.md (an adapter for a real arm starts from it) and the arm
// `heft arm-server` offers for trying the driver, the GUI's arm panel and the CLI without hardware.
// Several clients at once (driver.max_clients): the first to say hello controls the arm, the
// others observe (states; any client may stop the arm; a move from an observer is refused as
// busy). The arm stops when the controller's heartbeats stop for the watchdog time or it leaves;
// a client silent for driver.client_idle_s is dropped; a malformed line gets {"ok":false}.
// Silent sockets cannot starve a real client: a connection that has not said hello is dropped
// after driver.hello_idle_s, and at the cap the oldest of those gives its place to a newcomer
// once it has had driver.hello_grace_s to say hello (the controller and the others past their
// hello keep theirs); a newcomer with no place gets
// {"ok":false,"error":"busy: ..."} and is closed.
#include "hw/arm_drivers/driver_params.h"
#include "hw/net/tcp_socket.h"

#include <Eigen/Geometry>

#include <atomic>
#include <functional>
#include <optional>
#include <string>

namespace heft::hw {

// The simulated arm the server moves. By default one inside the driver.* limits, at the
// workspace's centre; `heft sim-serve` gives the rig's limits and home and watches the true pose
// (its camera renders what the served arm does).
struct ServedSimArm {
    std::optional<ArmLimits> limits;
    std::optional<Eigen::Vector3d> home_m;
    double lag_s = 0, noise_m = 0;  // of the pose it reports
    unsigned seed = 1;
    double dropAfter_s = 0;  // fault injection: every connection dropped and none taken this long after the start (0: never)
    // After each step of the simulation: the steady clock (seconds, as NetworkArm::now()) and
    // the gripper's true pose. Runs on the server's thread.
    std::function<void(double clock_s, const Eigen::Vector3d& position_m, const Eigen::Quaterniond& orientation)> onPose;
};

class JsonLinesArmServer {
public:
    // Listens on address:port (port 0: a free one). Heft's defaults listen on loopback only.
    JsonLinesArmServer(const std::string& address, int port, DriverParams params, double stateRate_hz = 50,
                       ServedSimArm arm = {});
    int port() const { return listener_.port(); }
    // Serves clients until `stop` becomes true. `log` receives one line per event.
    void run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log);

private:
    net::TcpListener listener_;
    DriverParams params_;
    double stateRate_hz_;
    ServedSimArm served_;
};

}  // namespace heft::hw
