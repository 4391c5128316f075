#include "hw/arm_drivers/jsonl_arm_server.h"

#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "hw/sim/sim_arm.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <list>
#include <vector>

namespace heft::hw {

namespace {

double seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr double kSendTimeout_s = 0.2;  // a client slower than this is dropped
constexpr size_t kMaxLine = 64 * 1024;  // the protocol's limit
constexpr double kLinger_s = 1.0;       // a dropped connection's peer has this long to read why
constexpr size_t kMaxLingering = 64;    // beyond, the oldest is closed at once (a flood holds no more)
constexpr double kMaxWait_s = 0.02;     // the loop looks at the clocks (idle, watchdog) at least this often

struct Client {
    int id = 0;
    net::TcpSocket socket;
    double connected_s = 0, lastHeard_s = 0, nextState_s = 0;
    bool greeted = false;
};

// At the cap a newcomer takes the place of the oldest connection that has not said hello, once
// that one has had helloGrace_s to say it: without the grace a burst of reconnections pushed a
// real client out before its hello, sent right after its connect, was read. Returns end() when
// none may give its place up yet.
std::list<Client>::iterator displaceable(std::list<Client>& clients, double now_s, double helloGrace_s) {
    return std::find_if(clients.begin(), clients.end(),
                        [&](const Client& c) { return !c.greeted && now_s - c.connected_s >= helloGrace_s; });
}

// When a connection that has not said hello may give its place up (infinity: none).
double nextDisplaceable_s(const std::list<Client>& clients, double helloGrace_s) {
    double t = std::numeric_limits<double>::infinity();
    for (const Client& c : clients)
        if (!c.greeted) t = std::min(t, c.connected_s + helloGrace_s);
    return t;
}

// A connection the server has dropped with a line saying why: its write side is shut and it is
// read (and the input discarded) until the peer closes or kLinger_s passes, so the line is not
// lost to the reset that closing on unread input sends.
struct Lingering {
    net::TcpSocket socket;
    double until_s = 0;
};

std::string secondsText(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", s);
    return buf;
}

}  // namespace

JsonLinesArmServer::JsonLinesArmServer(const std::string& address, int port, DriverParams params, double stateRate_hz,
                                       ServedSimArm arm)
    : listener_(address, port), params_(params), stateRate_hz_(stateRate_hz), served_(std::move(arm)) {
    params_.validate();
}

void JsonLinesArmServer::run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log) {
    ArmLimits limits = served_.limits.value_or(params_.limits());
    sim::SimArm arm(limits, served_.home_m.value_or(limits.workspace_m.center()), served_.lag_s, served_.noise_m,
                    served_.seed);
    const double t0 = seconds();
    std::list<Client> clients;
    std::list<Lingering> lingering;
    const Client* controller = nullptr;
    int nextId = 1;
    auto who = [](const Client& c) { return "client " + std::to_string(c.id); };
    const size_t maxClients = size_t(params_.max_clients);
    // Before its hello a connection is nobody: it gets the shorter idle limit and is the first to
    // give its place up, so silent sockets cannot starve a real client.
    const double helloIdle_s = std::min(params_.hello_idle_s, params_.client_idle_s);
    const double helloGrace_s = std::min(params_.hello_grace_s, helloIdle_s);
    // A newcomer is taken when it has a place, when a connection without a hello has had its
    // grace and gives its place up, or when all are past their hello (it is told busy). Otherwise
    // it waits in the listen backlog until the oldest silent one's grace is over.
    auto admitsNewcomer = [&](double now_s) {
        if (clients.size() < maxClients || (served_.dropAfter_s > 0 && now_s - t0 > served_.dropAfter_s)) return true;
        return std::all_of(clients.begin(), clients.end(), [](const Client& c) { return c.greeted; }) ||
               displaceable(clients, now_s, helloGrace_s) != clients.end();
    };
    auto dropWithReason = [&](net::TcpSocket socket, const std::string& error) {
        socket.sendAll(armAnswer(false, error) + "\n", 0.0);  // a fresh buffer takes one line at once
        socket.shutdownWrite();
        if (lingering.size() >= kMaxLingering) lingering.pop_front();
        lingering.push_back({std::move(socket), seconds() + kLinger_s});
    };

    while (!stop) {
        // One poll for everything: a line or a connection is served as soon as it comes (a fixed
        // sleep here once capped the server at a few hundred lines or connections a second).
        {
            double wait = clients.empty() && lingering.empty() ? 0.2 : kMaxWait_s;
            const double t = seconds();
            std::vector<const net::TcpSocket*> sockets;
            for (const Client& c : clients) {
                sockets.push_back(&c.socket);
                if (c.greeted) wait = std::min(wait, std::max(0.0, c.nextState_s - t));
            }
            for (const Lingering& l : lingering) sockets.push_back(&l.socket);
            const bool admits = admitsNewcomer(t);
            if (!admits) wait = std::min(wait, std::max(0.0, nextDisplaceable_s(clients, helloGrace_s) - t));
            net::waitForInput(admits ? &listener_ : nullptr, sockets, wait);
        }
        // New clients, one a pass so that those already in are read between arrivals (a hello
        // that has come is answered before a burst of newcomers could take its sender's place).
        // At the cap, the oldest connection that has not said hello gives its place up; the
        // controller and the other clients that have said hello keep theirs, and a newcomer with
        // no place left gets a line saying so rather than a connection that never answers.
        if (!admitsNewcomer(seconds())) {
            // it waits in the backlog for a grace to end or a client to leave
        } else if (net::TcpSocket s = listener_.accept(0.0); s.isOpen() && served_.dropAfter_s > 0 && seconds() - t0 > served_.dropAfter_s) {
            // after an injected drop nobody gets in (the socket closes unanswered)
        } else if (s.isOpen()) {
            const int id = nextId++;
            if (clients.size() >= maxClients) {
                if (auto silent = displaceable(clients, seconds(), helloGrace_s); silent != clients.end()) {
                    log(who(*silent) + " had not said hello: dropped for client " + std::to_string(id) +
                        " (driver.max_clients " + std::to_string(maxClients) + " reached)");
                    dropWithReason(std::move(silent->socket),
                                   "dropped: no hello yet and the arm server is full; a newer connection took the place");
                    clients.erase(silent);
                }
            }
            if (clients.size() < maxClients) {
                clients.push_back({id, std::move(s), seconds(), seconds(), 0, false});
                log(who(clients.back()) + " connected");
            } else {
                log("client " + std::to_string(id) + " refused: busy, " + std::to_string(clients.size()) +
                    " clients connected");
                dropWithReason(std::move(s), "busy: the arm server has its " + std::to_string(clients.size()) +
                                                 " clients (driver.max_clients), all past their hello; try again later");
            }
        }
        for (auto it = lingering.begin(); it != lingering.end();) {
            std::string line;
            net::TcpSocket::Read r = net::TcpSocket::Read::Ok;
            for (int n = 0; n < 64 && r == net::TcpSocket::Read::Ok; ++n) r = it->socket.readLine(line, 0.0, kMaxLine);
            it = r == net::TcpSocket::Read::Closed || seconds() > it->until_s ? lingering.erase(it) : std::next(it);
        }
        const double now = seconds();
        if (served_.dropAfter_s > 0 && now - t0 > served_.dropAfter_s && !clients.empty()) {
            // A cable pulled: every connection gone without a word, the arm stopped, nobody let in.
            arm.stop();
            log("fault injected: all " + std::to_string(clients.size()) + " connections dropped");
            clients.clear();
            controller = nullptr;
        }
        arm.advanceTo(now - t0);
        if (served_.onPose) served_.onPose(now, arm.truePosition(), arm.trueOrientation());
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
            bool tellWhy = false;  // a connection dropped before its hello is told why
            if (why.empty() && !c.greeted && now - c.lastHeard_s > helloIdle_s) {
                why = "sent nothing for " + secondsText(now - c.lastHeard_s) + " s and no hello: dropped";
                tellWhy = true;
            } else if (why.empty() && now - c.lastHeard_s > params_.client_idle_s) {
                why = "silent for " + secondsText(now - c.lastHeard_s) + " s: dropped";
            }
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
            if (tellWhy)
                dropWithReason(std::move(c.socket), "no hello within driver.hello_idle_s (" +
                                                        secondsText(helloIdle_s) + " s): dropped");
            it = clients.erase(it);
        }
    }
}

}  // namespace heft::hw
