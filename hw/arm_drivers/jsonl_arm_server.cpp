#include "hw/arm_drivers/jsonl_arm_server.h"

#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "hw/sim/sim_arm.h"

#include <chrono>
#include <list>
#include <thread>

namespace heft::hw {

namespace {

double seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr double kSendTimeout_s = 0.2;  // a client slower than this is dropped
constexpr size_t kMaxLine = 64 * 1024;  // the protocol's limit

struct Client {
    int id = 0;
    net::TcpSocket socket;
    double lastHeard_s = 0, nextState_s = 0;
    bool greeted = false;
};

}  // namespace

JsonLinesArmServer::JsonLinesArmServer(const std::string& address, int port, DriverParams params, double stateRate_hz)
    : listener_(address, port), params_(params), stateRate_hz_(stateRate_hz) {
    params_.validate();
}

void JsonLinesArmServer::run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log) {
    ArmLimits limits = params_.limits();
    sim::SimArm arm(limits, limits.workspace_m.center(), 0.0, 0.0, 1);
    const double t0 = seconds();
    std::list<Client> clients;
    const Client* controller = nullptr;
    int nextId = 1;
    auto who = [](const Client& c) { return "client " + std::to_string(c.id); };

    while (!stop) {
        // New clients: wait on the listener only while nobody is being served.
        if (clients.size() < size_t(params_.max_clients)) {
            net::TcpSocket s = listener_.accept(clients.empty() ? 0.2 : 0.0);
            if (s.isOpen()) {
                clients.push_back({nextId++, std::move(s), seconds(), 0, false});
                log(who(clients.back()) + " connected");
            }
        }
        const double now = seconds();
        arm.advanceTo(now - t0);
        for (auto it = clients.begin(); it != clients.end();) {
            Client& c = *it;
            std::string line, why;
            for (;;) {
                auto r = c.socket.readLine(line, 0.0, kMaxLine);
                if (r == net::TcpSocket::Read::Timeout) break;
                if (r == net::TcpSocket::Read::Closed) {
                    why = "left";
                    break;
                }
                c.lastHeard_s = now;
                ArmRequest q = parseArmRequest(line, params_.acceleration_mps2);
                std::string answer;
                using K = ArmRequest::Kind;
                if (q.kind == K::Bad) {
                    answer = armAnswer(false, q.error, q.idJson);
                } else if (q.kind == K::Hello) {
                    if (q.protocol != kArmProtocol) {
                        answer = armAnswer(false, std::string("this arm speaks ") + kArmProtocol, q.idJson);
                    } else {
                        c.greeted = true;
                        if (!controller) controller = &c;
                        answer = armHelloAnswer(arm.name(), controller == &c ? "control" : "observe");
                        log(who(c) + (controller == &c ? " controls the arm" : " observes"));
                    }
                } else if (!c.greeted) {
                    answer = armAnswer(false, "say hello first", q.idJson);
                } else if (q.kind == K::Heartbeat) {
                    continue;  // heard; no answer
                } else if (q.kind == K::Stop) {
                    arm.stop();  // any client may stop the arm
                    log("stop from " + who(c));
                    answer = armAnswer(true, "", q.idJson);
                } else if (controller && controller != &c) {
                    answer = armAnswer(false, "busy: another client controls the arm; this one observes", q.idJson);
                } else {
                    controller = &c;  // control that was given up is free to take
                    // The arm checks too: a second line of defence behind the driver's.
                    if (std::string bad = checkMotion(q.motion, limits); !bad.empty()) {
                        answer = armAnswer(false, bad, q.idJson);
                    } else {
                        arm.execute(q.motion);
                        log("move through " + std::to_string(q.motion.waypoints_m.size()) + " waypoints");
                        answer = armAnswer(true, "", q.idJson);
                    }
                }
                if (!c.socket.sendAll(answer + "\n", kSendTimeout_s)) {
                    why = "stopped reading";
                    break;
                }
            }
            if (why.empty() && now - c.lastHeard_s > params_.client_idle_s)
                why = "silent for " + std::to_string(int(now - c.lastHeard_s)) + " s: dropped";
            if (why.empty() && c.greeted && now >= c.nextState_s) {
                if (!c.socket.sendAll(armStateReport(now - t0, arm.state(), arm.busy()) + "\n", kSendTimeout_s))
                    why = "stopped reading";
                c.nextState_s = now + 1.0 / stateRate_hz_;
            }
            if (why.empty() && controller == &c && now - c.lastHeard_s > params_.watchdog_s && arm.busy()) {
                arm.stop();
                log("watchdog: no heartbeat from " + who(c) + " for " + std::to_string(now - c.lastHeard_s) +
                    " s, arm stopped");
            }
            if (why.empty()) {
                ++it;
                continue;
            }
            if (controller == &c) {
                controller = nullptr;
                if (arm.busy()) arm.stop();
                log(who(c) + " " + why + "; arm stopped");
            } else {
                log(who(c) + " " + why);
            }
            it = clients.erase(it);
        }
        if (!clients.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
}

}  // namespace heft::hw
