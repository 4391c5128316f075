#pragma once
// Universal Robots (CB3 and e-Series), the most widely used arm in research labs, through the two
// interfaces every controller has without extra software: URScript programs sent to the secondary
// interface (port 30002) and the real-time state stream (port 30003, 125/500 Hz, the TCP pose at
// byte 444). Each motion is one program with a watchdog thread: it halts the program when the
// heartbeat, a secondary program Heft sends every driver.heartbeat_s that counts in an output
// integer register, stops changing for driver.watchdog_s. So the arm stops when Heft dies, hangs,
// or loses the network, and Heft never needs to listen on a socket.
#include "hw/arm_drivers/network_arm.h"
#include "hw/net/tcp_socket.h"

namespace heft::hw {

// The URScript of one motion (pure, for tests and for reading): movel through each waypoint at
// the current tool orientation, with the heartbeat watchdog.
std::string urMotionScript(const MotionCommand& command, const DriverParams& params);
std::string urHeartbeatScript(int reg, int64_t count);
std::string urStopScript(double deceleration_mps2);

// The TCP pose of one real-time packet (the whole packet, its length field first). False when the
// packet is not a real-time state (wrong length, not finite).
bool parseUrRealtime(const std::string& packet, ArmState& out, double& tcpSpeed_mps);

class UrArm : public NetworkArm {
public:
    UrArm(const std::string& host, int secondaryPort, int realtimePort, const DriverParams& params);
    ~UrArm() override;

protected:
    bool pollState(double timeout_s) override;
    bool sendHeartbeat() override;
    bool sendMotion(const MotionCommand& command) override;
    bool sendStop() override;

private:
    net::TcpSocket script_, realtime_;
    int64_t beats_ = 0;
};

}  // namespace heft::hw
