#pragma once
// Heft's JSON-lines arm protocol over TCP (docs/arm-protocol.md), for arms without a protocol of
// their own: one JSON object per line each way. Heft sends hello, move, stop and a heartbeat every
// driver.heartbeat_s; the arm streams its state and answers each command with ok or an error.
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/net/tcp_socket.h"

namespace heft::hw {

class JsonLinesArm : public NetworkArm {
public:
    // Connects and shakes hands; throws heft::Error naming host:port when that fails.
    JsonLinesArm(const std::string& host, int port, const DriverParams& params);
    ~JsonLinesArm() override;
    // "control", or "observe" when another client controls the arm (its moves are refused as busy).
    const std::string& role() const { return role_; }

protected:
    bool pollState(double timeout_s) override;
    bool sendHeartbeat() override;
    bool sendMotion(const MotionCommand& command) override;
    bool sendStop() override;

private:
    bool sendLine(const std::string& line);
    std::string where_, role_ = "control";
    net::TcpSocket socket_;
    int64_t seq_ = 0;
};

}  // namespace heft::hw
