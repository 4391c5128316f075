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
    std::string line;
    // The arm may already stream states; the first answer with "ok" is the handshake's.
    for (int i = 0; i < 100; ++i) {
        auto r = socket_.readLine(line, params.connect_timeout_s, 64 * 1024);
        if (r != net::TcpSocket::Read::Ok)
            throw Error(where_ + ": no answer to hello within " + std::to_string(params.connect_timeout_s) +
                        " s (not a " + kArmProtocol + " arm?)");
        nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.is_object())
            throw Error(where_ + ": the arm answered garbage to hello: '" + line.substr(0, 80) + "'");
        if (j.contains("ok")) {
            if (!j["ok"].is_boolean() || !j["ok"].get<bool>())
                throw Error(where_ + ": the arm refused the handshake: " + j.value("error", std::string("no reason")));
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
        nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.is_object()) {
            std::lock_guard lock(sendMutex_);
            sendStop();
            onFault("the arm answered garbage: '" + line.substr(0, 80) + "'; stopped it and closed the connection");
            socket_.close();
            return true;
        }
        if (j.contains("state")) {
            const auto& s = j["state"];
            try {
                auto p = s.at("position_m").get<std::vector<double>>();
                ArmState a;
                if (p.size() != 3) throw std::invalid_argument("position");
                a.position_m = {p[0], p[1], p[2]};
                if (s.contains("orientation_wxyz")) {
                    auto q = s["orientation_wxyz"].get<std::vector<double>>();
                    if (q.size() != 4) throw std::invalid_argument("orientation");
                    a.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
                }
                a.moving = s.value("moving", false);
                if (!a.position_m.allFinite()) throw std::invalid_argument("not finite");
                onState(a);
            } catch (const std::exception&) {
                std::lock_guard lock(sendMutex_);
                sendStop();
                onFault("the arm sent a malformed state: '" + line.substr(0, 80) + "'; stopped it");
                socket_.close();
                return true;
            }
        } else if (j.contains("ok") && j["ok"].is_boolean() && !j["ok"].get<bool>()) {
            onRefused("the arm refused a command: " + j.value("error", std::string("no reason")));
        }
    }
}

bool JsonLinesArm::sendHeartbeat() { return sendLine(nlohmann::json{{"cmd", "heartbeat"}, {"seq", ++seq_}}.dump()); }

bool JsonLinesArm::sendMotion(const MotionCommand& c) {
    nlohmann::json w = nlohmann::json::array();
    for (const auto& p : c.waypoints_m) w.push_back({p.x(), p.y(), p.z()});
    return sendLine(nlohmann::json{{"cmd", "move"},
                                   {"id", ++seq_},
                                   {"waypoints", w},
                                   {"speed_mps", c.speed_mps},
                                   {"acceleration_mps2", c.acceleration_mps2}}
                        .dump());
}

bool JsonLinesArm::sendStop() { return sendLine(R"({"cmd":"stop"})"); }

}  // namespace heft::hw
