#include "hw/arm_drivers/jsonl_arm.h"

#include "core/error.h"

#include <nlohmann/json.hpp>

namespace heft::hw {

namespace {
constexpr double kSendTimeout_s = 0.2;  // a peer that takes longer is treated as gone
}

JsonLinesArm::JsonLinesArm(const std::string& host, int port, const DriverParams& params)
    : NetworkArm("jsonl arm " + host + ":" + std::to_string(port), params),
      where_(host + ":" + std::to_string(port)) {
    socket_ = net::TcpSocket::connect(host, port, params.connect_timeout_s);
    nlohmann::json hello = {{"cmd", "hello"}, {"protocol", kArmProtocol}, {"watchdog_s", params.watchdog_s}};
    if (!sendLine(hello.dump())) throw Error(where_ + ": the connection closed during the handshake");
    // One deadline for the whole handshake: the arm may stream states first, but a peer that
    // never answers hello (however much else it sends) is not an arm.
    const double deadline = NetworkArm::now() + params.connect_timeout_s;
    std::string line;
    for (;;) {
        double left = deadline - NetworkArm::now();
        auto r = left > 0 ? socket_.readLine(line, left, 64 * 1024) : net::TcpSocket::Read::Timeout;
        if (r == net::TcpSocket::Read::Closed) throw Error(where_ + ": the connection closed during the handshake");
        if (r != net::TcpSocket::Read::Ok)
            throw Error(where_ + ": no answer to hello within " + std::to_string(params.connect_timeout_s) +
                        " s (not a " + kArmProtocol + " arm?)");
        ArmReport a = parseArmReport(line);
        if (a.kind == ArmReport::Kind::Bad) throw Error(where_ + ": the arm answered hello with " + a.error);
        if (a.kind == ArmReport::Kind::Refused) throw Error(where_ + ": the arm refused the handshake: " + a.error);
        if (a.kind == ArmReport::Kind::Accepted) {
            role_ = a.role;
            break;
        }
    }
    startIo();
    if (!waitForFirstState(params.connect_timeout_s)) {
        stopIo();
        throw Error(where_ + ": the arm sent no state within " + std::to_string(params.connect_timeout_s) + " s of the handshake");
    }
}

JsonLinesArm::~JsonLinesArm() { stopIo(); }

bool JsonLinesArm::sendLine(const std::string& line) { return socket_.sendAll(line + "\n", kSendTimeout_s); }

bool JsonLinesArm::pollState(double timeout_s) {
    std::string line;
    for (;;) {
        auto r = socket_.readLine(line, timeout_s, 64 * 1024);
        if (r == net::TcpSocket::Read::Timeout) return true;
        if (r == net::TcpSocket::Read::Closed) return false;
        timeout_s = 0;  // drain what has arrived, then return
        ArmReport a = parseArmReport(line);
        if (a.kind == ArmReport::Kind::State) {
            onState(a.state);
        } else if (a.kind == ArmReport::Kind::Refused) {
            onRefused("the arm refused a command: " + a.error);
        } else if (a.kind == ArmReport::Kind::Bad) {
            // A state that is not finite, an orientation that is not a rotation, garbage: the
            // arm cannot be trusted to be where it says.
            std::lock_guard lock(sendMutex_);
            sendStop();
            onFault("the arm sent " + a.error + "; stopped it and closed the connection");
            socket_.close();
            return true;
        }
    }
}

bool JsonLinesArm::sendHeartbeat() { return sendLine(nlohmann::json{{"cmd", "heartbeat"}, {"seq", ++seq_}}.dump()); }

bool JsonLinesArm::sendMotion(const MotionCommand& c) {
    nlohmann::json w = nlohmann::json::array();
    for (const auto& p : c.waypoints_m) w.push_back({p.x(), p.y(), p.z()});
    nlohmann::json move{{"cmd", "move"},
                        {"id", ++seq_},
                        {"waypoints", w},
                        {"speed_mps", c.speed_mps},
                        {"acceleration_mps2", c.acceleration_mps2}};
    if (!c.orientations.empty()) {
        nlohmann::json o = nlohmann::json::array();
        for (const auto& q : c.orientations) o.push_back({q.w(), q.x(), q.y(), q.z()});
        move["orientations_wxyz"] = o;
    }
    return sendLine(move.dump());
}

bool JsonLinesArm::sendStop() { return sendLine(R"({"cmd":"stop"})"); }

}  // namespace heft::hw
