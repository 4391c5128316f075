// The arm server at its client limit (issue 41): silent sockets and an attacker that reconnects
// never starve a real client, whose hello is answered within 1 s every time, even when it comes
// a while after its connect; a client over the cap
// is told busy; a socket that never says hello is dropped sooner than a client that did; rapid
// connect/close runs without the 1 s stalls of a full listen backlog. And the driver refuses a
// state whose position no arm could report (5e87 m).
#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "hw/arm_drivers/jsonl_arm_server.h"
#include "hw/net/tcp_socket.h"
#include "arm_test_support.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

using namespace heft;
using namespace heft::hw;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

using Server = test::ServedArm;

const std::string kHello = std::string(R"({"cmd":"hello","protocol":")") + kArmProtocol + "\"}";

// The first line from the server that is not a state, within timeout_s (null when none came).
nlohmann::json answer(net::TcpSocket& s, double timeout_s) {
    const auto t0 = Clock::now();
    std::string line;
    while (since(t0) < timeout_s) {
        auto r = s.readLine(line, 0.05);
        if (r == net::TcpSocket::Read::Closed) return nullptr;
        if (r != net::TcpSocket::Read::Ok) continue;
        auto j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_object() && !j.contains("state")) return j;
    }
    return nullptr;
}

// True when the server closes the socket within timeout_s (lines before the close are read).
bool closedWithin(net::TcpSocket& s, double timeout_s) {
    const auto t0 = Clock::now();
    std::string line;
    while (since(t0) < timeout_s)
        if (s.readLine(line, 0.05) == net::TcpSocket::Read::Closed) return true;
    return false;
}

// Holds `count` connections that never say anything and reconnects each one the server drops at
// once: an attacker that keeps every place taken.
struct SilentAttacker {
    SilentAttacker(int port, int count) {
        thread = std::thread([this, port, count] {
            std::vector<net::TcpSocket> sockets(static_cast<size_t>(count));
            while (!stop) {
                for (auto& s : sockets) {
                    std::string line;
                    while (s.isOpen() && s.readLine(line, 0.0) == net::TcpSocket::Read::Ok) {
                    }
                    if (s.isOpen()) continue;
                    try {
                        s = net::TcpSocket::connect("127.0.0.1", port, 1.0);
                        ++connections;
                    } catch (const Error&) {
                    }
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
        });
    }
    ~SilentAttacker() {
        stop = true;
        thread.join();
    }
    std::atomic<bool> stop{false};
    std::atomic<int> connections{0};
    std::thread thread;
};

// Idle limits far longer than the test, so only the server's eviction can make room (before the
// fix a real client waited in the listen backlog until an idle drop, past its hello deadline).
DriverParams patientParams() {
    DriverParams p = test::fastDriverParams();
    p.client_idle_s = 60;
    p.hello_idle_s = 30;
    return p;
}

}  // namespace

TEST(ArmServerLimits, SilentSocketsAndAReconnectingAttackerNeverStarveARealClient) {
    DriverParams p = patientParams();
    Server served(p);
    const int port = served.server.port();
    SilentAttacker attacker(port, p.max_clients);
    ASSERT_TRUE(test::waitUntil([&] { return attacker.connections >= p.max_clients; }, 3.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the attacker holds every place

    for (int attempt = 0; attempt < 5; ++attempt) {
        const auto t0 = Clock::now();
        net::TcpSocket real = net::TcpSocket::connect("127.0.0.1", port, 1.0);
        // Every other client is slow to say hello, as one on a loaded machine is: within
        // driver.hello_grace_s no reconnection takes its place (without the grace, eight did in a few ms).
        if (attempt % 2 == 1) std::this_thread::sleep_for(std::chrono::duration<double>(p.hello_grace_s * 0.2));
        ASSERT_TRUE(real.sendAll(kHello + "\n", 1.0));
        auto a = answer(real, 1.0);
        ASSERT_TRUE(a.is_object()) << "attempt " << attempt << ": no answer to hello within 1 s";
        EXPECT_EQ(a.value("ok", false), true) << "attempt " << attempt << ": " << a.dump();
        EXPECT_LT(since(t0), 1.0) << "attempt " << attempt;
        if (attempt == 0) {
            EXPECT_EQ(a.value("role", ""), "control");
            // Past its hello the controller keeps its place while the attacker goes on reconnecting.
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
            ASSERT_TRUE(real.sendAll("{\"cmd\":\"stop\"}\n", 1.0));
            EXPECT_EQ(answer(real, 1.0).value("ok", false), true) << "the controller lost its place";
        }
    }
    // Heft's own driver too: connect, hello and the first state within its 1 s deadlines.
    const auto t0 = Clock::now();
    JsonLinesArm arm("127.0.0.1", port, p);
    EXPECT_TRUE(arm.connected());
    EXPECT_LT(since(t0), 2.0);
    EXPECT_GT(attacker.connections, p.max_clients + 5) << "the attacker was supposed to keep reconnecting";
}

TEST(ArmServerLimits, AClientOverTheCapIsToldBusy) {
    DriverParams p = patientParams();
    p.max_clients = 2;
    Server served(p);
    const int port = served.server.port();
    net::TcpSocket a = net::TcpSocket::connect("127.0.0.1", port, 1.0), b = net::TcpSocket::connect("127.0.0.1", port, 1.0);
    ASSERT_TRUE(a.sendAll(kHello + "\n", 1.0) && b.sendAll(kHello + "\n", 1.0));
    EXPECT_EQ(answer(a, 1.0).value("role", ""), "control");
    EXPECT_EQ(answer(b, 1.0).value("role", ""), "observe");

    // Both are past their hello: a third gets an answer, not a connection that never speaks.
    net::TcpSocket c = net::TcpSocket::connect("127.0.0.1", port, 1.0);
    ASSERT_TRUE(c.sendAll(kHello + "\n", 1.0));
    auto busy = answer(c, 1.0);
    ASSERT_TRUE(busy.is_object()) << "no answer over the cap";
    EXPECT_EQ(busy.value("ok", true), false);
    EXPECT_EQ(busy.value("error", "").rfind("busy: ", 0), 0u) << busy.dump();
    EXPECT_TRUE(closedWithin(c, 2.0));
    try {
        JsonLinesArm refused("127.0.0.1", port, p);
        ADD_FAILURE() << "the driver connected over the cap";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("busy"), std::string::npos) << e.what();
    }
    // The two inside are served as before.
    ASSERT_TRUE(a.sendAll("{\"cmd\":\"stop\"}\n", 1.0));
    EXPECT_EQ(answer(a, 1.0).value("ok", false), true);
}

TEST(ArmServerLimits, ASocketThatNeverSaysHelloIsDroppedSooner) {
    DriverParams p = test::fastDriverParams();
    p.client_idle_s = 5;
    p.hello_idle_s = 0.2;
    Server served(p);
    const int port = served.server.port();
    net::TcpSocket greeted = net::TcpSocket::connect("127.0.0.1", port, 1.0);
    ASSERT_TRUE(greeted.sendAll(kHello + "\n", 1.0));
    ASSERT_EQ(answer(greeted, 1.0).value("ok", false), true);

    const auto t0 = Clock::now();
    net::TcpSocket silent = net::TcpSocket::connect("127.0.0.1", port, 1.0);
    auto why = answer(silent, 3.0);
    ASSERT_TRUE(why.is_object()) << "the silent socket was not told why it was dropped";
    EXPECT_NE(why.value("error", "").find("hello_idle_s"), std::string::npos) << why.dump();
    EXPECT_TRUE(closedWithin(silent, 2.0));
    EXPECT_GT(since(t0), 0.15);
    EXPECT_LT(since(t0), 2.0);
    // The client that said hello, silent as long, is still served (driver.client_idle_s, 5 s).
    ASSERT_TRUE(greeted.sendAll("{\"cmd\":\"stop\"}\n", 1.0));
    EXPECT_EQ(answer(greeted, 1.0).value("ok", false), true);
}

TEST(ArmServerLimits, RapidConnectAndCloseDoesNotStall) {
    DriverParams p = patientParams();
    Server served(p);
    const int port = served.server.port();
    // As in the issue: seven silent sockets hold places, the eighth is the one that churns.
    std::vector<net::TcpSocket> silent;
    for (int i = 0; i < p.max_clients - 1; ++i) silent.push_back(net::TcpSocket::connect("127.0.0.1", port, 1.0));

    // A full listen backlog drops the SYN and the kernel retries after 1 s: the stall this catches.
    auto t0 = Clock::now();
    double slowest = 0;
    for (int i = 0; i < 50; ++i) {
        const auto t = Clock::now();
        net::TcpSocket s = net::TcpSocket::connect("127.0.0.1", port, 3.0);
        s.close();
        slowest = std::max(slowest, since(t));
    }
    EXPECT_LT(since(t0), 5.0) << "50 connect/close cycles";
    EXPECT_LT(slowest, 0.9) << "a connect stalled";

    // And with a hello each time: every one answered.
    t0 = Clock::now();
    for (int i = 0; i < 20; ++i) {
        net::TcpSocket s = net::TcpSocket::connect("127.0.0.1", port, 3.0);
        ASSERT_TRUE(s.sendAll(kHello + "\n", 1.0));
        ASSERT_EQ(answer(s, 1.0).value("ok", false), true) << "hello " << i;
    }
    EXPECT_LT(since(t0), 5.0) << "20 connect/hello/close cycles";
}

TEST(ArmStateBounds, APositionNoArmCouldReachIsRefused) {
    auto state = [](const char* position) {
        return parseArmReport(std::string(R"({"state":{"position_m":)") + position + R"(,"moving":false}})");
    };
    EXPECT_EQ(state("[0.3,-0.2,0.5]").kind, ArmReport::Kind::State);
    EXPECT_EQ(state("[50,50,50]").kind, ArmReport::Kind::State);  // 87 m away: a gantry, perhaps
    EXPECT_EQ(state("[60,60,60]").kind, ArmReport::Kind::Bad);    // 104 m away
    ASSERT_EQ(state("[5e87,0,0.3]").kind, ArmReport::Kind::Bad);
    ArmReport absurd = state("[5e87,0,0.3]");
    EXPECT_NE(absurd.error.find("5e+87"), std::string::npos) << absurd.error;
    EXPECT_NE(absurd.error.find("100 m"), std::string::npos) << absurd.error;
    EXPECT_EQ(state("[0,-101,0]").kind, ArmReport::Kind::Bad);
    EXPECT_EQ(state("[1e200,1e200,1e200]").kind, ArmReport::Kind::Bad);  // no overflow to a finite verdict
    EXPECT_EQ(state("[0,0,99.9]").kind, ArmReport::Kind::State);
}

TEST(ArmStateBounds, TheDriverStopsAnArmReportingAnAbsurdPosition) {
    net::TcpListener listener("127.0.0.1", 0);
    std::atomic<bool> sawStop{false};
    std::thread fakeArm([&] {
        net::TcpSocket s = listener.accept(3.0);
        if (!s.isOpen()) return;
        std::string line;
        s.readLine(line, 2.0);
        s.sendAll("{\"ok\":true,\"arm\":\"fake\"}\n", 1.0);
        s.sendAll(R"({"state":{"position_m":[0.1,0,0.3],"moving":false}})"
                  "\n",
                  1.0);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        s.sendAll(R"({"state":{"position_m":[5e87,0,0.3],"moving":false}})"
                  "\n",
                  1.0);
        const auto t0 = Clock::now();
        while (since(t0) < 2.0) {
            auto r = s.readLine(line, 0.05);
            if (r == net::TcpSocket::Read::Closed) break;
            if (r == net::TcpSocket::Read::Ok && line.find("\"stop\"") != std::string::npos) sawStop = true;
        }
    });
    {
        JsonLinesArm arm("127.0.0.1", listener.port(), test::fastDriverParams());
        EXPECT_TRUE(test::waitUntil([&] { return !arm.connected(); }, 2.0)) << "the absurd state was accepted";
        EXPECT_NE(arm.fault().find("5e+87"), std::string::npos) << arm.fault();
        EXPECT_NEAR(arm.state().position_m.x(), 0.1, 1e-9) << "the absurd position became the arm's state";
    }
    fakeArm.join();
    EXPECT_TRUE(sawStop) << "the driver did not send stop";
}
