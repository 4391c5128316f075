#include "hw/arm_drivers/jsonl_arm_server.h"

#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/sim/sim_arm.h"

#include <nlohmann/json.hpp>

#include <chrono>

namespace heft::hw {

namespace {
double seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

JsonLinesArmServer::JsonLinesArmServer(const std::string& address, int port, DriverParams params, double stateRate_hz)
    : listener_(address, port), params_(params), stateRate_hz_(stateRate_hz) {
    params_.validate();
}

void JsonLinesArmServer::run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log) {
    ArmLimits limits = params_.limits();
    sim::SimArm arm(limits, limits.workspace_m.center(), 0.0, 0.0, 1);
    const double t0 = seconds();
    while (!stop) {
        net::TcpSocket client = listener_.accept(0.2);
        if (!client.isOpen()) continue;
        log("client connected");
        double lastHeard = seconds(), nextState = lastHeard;
        bool greeted = false;
        std::string line;
        while (!stop && client.isOpen()) {
            arm.advanceTo(seconds() - t0);
            auto r = client.readLine(line, 0.005, 64 * 1024);
            if (r == net::TcpSocket::Read::Closed) break;
            if (r == net::TcpSocket::Read::Ok) {
                lastHeard = seconds();
                nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
                std::string cmd = j.is_object() ? j.value("cmd", std::string()) : std::string();
                nlohmann::json reply = {{"ok", true}};
                if (cmd == "hello") {
                    if (j.value("protocol", std::string()) != kArmProtocol)
                        reply = {{"ok", false}, {"error", std::string("this arm speaks ") + kArmProtocol}};
                    else
                        greeted = true, reply["arm"] = arm.name();
                } else if (!greeted) {
                    reply = {{"ok", false}, {"error", "say hello first"}};
                } else if (cmd == "heartbeat") {
                    continue;  // heard; no answer
                } else if (cmd == "stop") {
                    arm.stop();
                    log("stop");
                } else if (cmd == "move") {
                    try {
                        MotionCommand m;
                        for (const auto& w : j.at("waypoints")) m.waypoints_m.emplace_back(w.at(0), w.at(1), w.at(2));
                        m.speed_mps = j.at("speed_mps").get<double>();
                        m.acceleration_mps2 = j.value("acceleration_mps2", params_.acceleration_mps2);
                        // The arm checks too: a second line of defence behind the driver's.
                        if (std::string why = checkMotion(m, limits); !why.empty()) throw Error(why);
                        arm.execute(m);
                        log("move through " + std::to_string(m.waypoints_m.size()) + " waypoints");
                    } catch (const std::exception& e) {
                        reply = {{"ok", false}, {"error", e.what()}};
                    }
                    if (j.contains("id")) reply["id"] = j["id"];
                } else {
                    reply = {{"ok", false}, {"error", "unknown command '" + cmd + "'"}};
                }
                if (!client.sendAll(reply.dump() + "\n", 0.2)) break;
            }
            double now = seconds();
            if (greeted && now - lastHeard > params_.watchdog_s && arm.busy()) {
                arm.stop();
                log("watchdog: no heartbeat for " + std::to_string(now - lastHeard) + " s, arm stopped");
            }
            if (greeted && now >= nextState) {
                ArmState s = arm.state();
                const auto& q = s.orientation;
                nlohmann::json state = {{"state",
                                         {{"t", now - t0},
                                          {"position_m", {s.position_m.x(), s.position_m.y(), s.position_m.z()}},
                                          {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                                          {"moving", arm.busy()}}}};
                if (!client.sendAll(state.dump() + "\n", 0.2)) break;
                nextState = now + 1.0 / stateRate_hz_;
            }
        }
        if (arm.busy()) arm.stop();
        log("client left; arm stopped");
    }
}

}  // namespace heft::hw
