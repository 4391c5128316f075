// The arm drivers against fake arm servers on loopback, started by the tests: limits refused
// before sending, heartbeats, the watchdogs on both sides, dropped connections, garbage, a server
// that never answers; the UR real-time parser and script; the pose history for frame times.
#include "core/error.h"
#include "hw/arm_drivers/arm_state_history.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/arm_drivers/jsonl_arm_server.h"
#include "hw/arm_drivers/ur_arm.h"
#include "hw/net/tcp_socket.h"
#include "arm_test_support.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <mutex>
#include <thread>

using namespace heft;
using namespace heft::hw;
using Clock = std::chrono::steady_clock;

namespace {

DriverParams fastParams() { return test::fastDriverParams(); }

using test::waitUntil;

// The reference server (the simulated arm) on a free loopback port, in a thread.
struct ServedArm {
    explicit ServedArm(DriverParams p = fastParams()) : server("127.0.0.1", 0, p) {
        thread = std::thread([this] {
            server.run(stop, [this](const std::string& l) {
                std::lock_guard lock(mutex);
                log.push_back(l);
            });
        });
    }
    ~ServedArm() {
        stop = true;
        thread.join();
    }
    bool logged(const std::string& what) {
        std::lock_guard lock(mutex);
        for (const auto& l : log)
            if (l.find(what) != std::string::npos) return true;
        return false;
    }
    JsonLinesArmServer server;
    std::atomic<bool> stop{false};
    std::thread thread;
    std::mutex mutex;
    std::vector<std::string> log;
};

// A scripted server: accepts one client and hands the socket to `behaviour`.
struct FakeServer {
    explicit FakeServer(std::function<void(net::TcpSocket&)> behaviour) : listener("127.0.0.1", 0) {
        thread = std::thread([this, behaviour] {
            net::TcpSocket s = listener.accept(3.0);
            if (s.isOpen()) behaviour(s);
        });
    }
    ~FakeServer() { thread.join(); }
    net::TcpListener listener;
    std::thread thread;
};

void answerHello(net::TcpSocket& s) {
    std::string line;
    s.readLine(line, 2.0);
    s.sendAll("{\"ok\":true,\"arm\":\"fake\"}\n", 1.0);
}

std::string stateLine(double x, bool moving) {
    return nlohmann::json{{"state", {{"position_m", {x, 0.0, 0.3}}, {"moving", moving}}}}.dump() + "\n";
}

MotionCommand smallSquare() { return squarePath({0, 0, 0.4}, 0.04, 0.2); }

}  // namespace

TEST(ArmStateHistory, InterpolatesAtFrameTimes) {
    ArmStateHistory h;
    ArmState a, b;
    a.time_s = 1.0, a.position_m = {0, 0, 0};
    b.time_s = 2.0, b.position_m = {1, 0, 0};
    b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
    h.push(a);
    h.push(b);
    auto m = h.at(1.25);
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->position_m.x(), 0.25, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(m->orientation).angle(), 0.25, 1e-9);
    EXPECT_TRUE(h.at(2.05));   // just past the newest: the newest stands
    EXPECT_FALSE(h.at(2.5));   // far past it: unknown, not guessed
    EXPECT_FALSE(h.at(0.5));
}

TEST(JsonLinesArm, MovesTheServedArmAndStreamsItsState) {
    ServedArm served;
    JsonLinesArm arm("127.0.0.1", served.server.port(), fastParams());
    ASSERT_TRUE(waitUntil([&] { return arm.state().position_m.z() > 0.1; }, 2.0));
    arm.execute(smallSquare());
    EXPECT_TRUE(arm.busy());
    ASSERT_TRUE(waitUntil([&] { return !arm.busy(); }, 5.0)) << arm.fault();
    EXPECT_TRUE(arm.fault().empty()) << arm.fault();
    EXPECT_NEAR(arm.state().position_m.x(), -0.02, 1e-3);  // back at the square's first corner
    EXPECT_NEAR(arm.state().position_m.z(), 0.38, 1e-3);
    // The pose at a frame's time comes from the history.
    EXPECT_TRUE(arm.stateAt(NetworkArm::now()));
    EXPECT_TRUE(served.logged("move through 5 waypoints"));
}

TEST(JsonLinesArm, RefusesCommandsOutsideTheLimitsBeforeSending) {
    ServedArm served;
    JsonLinesArm arm("127.0.0.1", served.server.port(), fastParams());
    MotionCommand outside = squarePath({0, 0, 0.4}, 2.0, 0.1);
    MotionCommand fast = smallSquare();
    fast.speed_mps = 0.3;
    MotionCommand jerky = smallSquare();
    jerky.acceleration_mps2 = 0.8;
    for (const auto& m : {outside, fast, jerky}) {
        try {
            arm.execute(m);
            FAIL() << "a command outside the limits must be refused";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("refused before sending"), std::string::npos) << e.what();
        }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_FALSE(served.logged("move")) << "nothing may reach the arm";
    EXPECT_FALSE(arm.busy());
}

TEST(JsonLinesArm, ServerStopsTheArmWhenHeartbeatsStop) {
    ServedArm served;
    // A client that says hello, starts a motion and then falls silent (a hung Heft).
    net::TcpSocket s = net::TcpSocket::connect("127.0.0.1", served.server.port(), 1.0);
    std::string line;
    ASSERT_TRUE(s.sendAll(std::string("{\"cmd\":\"hello\",\"protocol\":\"") + kArmProtocol + "\"}\n", 1.0));
    ASSERT_TRUE(s.sendAll(R"({"cmd":"move","waypoints":[[0.2,0,0.4],[0.2,0,0.6]],"speed_mps":0.05})" "\n", 1.0));
    ASSERT_TRUE(waitUntil([&] { return served.logged("watchdog: no heartbeat"); }, 3.0));
    // A client that leaves mid-motion: the arm stops too.
    net::TcpSocket s2;
    s.close();
    ASSERT_TRUE(waitUntil([&] { return served.logged("left; arm stopped"); }, 3.0));
}

TEST(JsonLinesArm, ADroppedConnectionStopsTheMotion) {
    FakeServer fake([](net::TcpSocket& s) {
        answerHello(s);
        for (int i = 0; i < 10; ++i) {
            s.sendAll(stateLine(0.01 * i, true), 1.0);
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        s.close();  // the cable is pulled
    });
    JsonLinesArm arm("127.0.0.1", fake.listener.port(), fastParams());
    arm.execute(smallSquare());
    ASSERT_TRUE(waitUntil([&] { return !arm.connected(); }, 3.0));
    EXPECT_FALSE(arm.busy());
    EXPECT_NE(arm.fault().find("dropped"), std::string::npos) << arm.fault();
    EXPECT_THROW(arm.execute(smallSquare()), Error);
}

TEST(JsonLinesArm, SilentArmTripsTheDriversWatchdog) {
    std::atomic<bool> release{false};
    std::string received;
    FakeServer fake([&](net::TcpSocket& s) {
        answerHello(s);
        s.sendAll(stateLine(0, false), 1.0);
        // Then no state at all, the socket open: a controller that hangs.
        std::string line;
        while (!release) {
            if (s.readLine(line, 0.05) == net::TcpSocket::Read::Ok && line.find("stop") != std::string::npos)
                received = line;
        }
    });
    JsonLinesArm arm("127.0.0.1", fake.listener.port(), fastParams());
    ASSERT_TRUE(waitUntil([&] { return !arm.connected(); }, 3.0));
    EXPECT_NE(arm.fault().find("watchdog"), std::string::npos) << arm.fault();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    release = true;
    EXPECT_NE(received.find("stop"), std::string::npos) << "the driver sends stop when the watchdog trips";
}

TEST(JsonLinesArm, GarbageFromTheArmStopsIt) {
    FakeServer fake([](net::TcpSocket& s) {
        answerHello(s);
        s.sendAll(stateLine(0, false), 1.0);
        s.sendAll("\x01\x02 PROTOCOL ERROR 42\n", 1.0);
        std::string line;
        s.readLine(line, 1.0);
    });
    JsonLinesArm arm("127.0.0.1", fake.listener.port(), fastParams());
    ASSERT_TRUE(waitUntil([&] { return !arm.connected(); }, 3.0));
    EXPECT_NE(arm.fault().find("garbage"), std::string::npos) << arm.fault();
}

TEST(JsonLinesArm, ASlowServerCannotHangTheCaller) {
    std::atomic<bool> release{false};
    FakeServer fake([&](net::TcpSocket&) {
        while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(10));  // never answers hello
    });
    DriverParams p = fastParams();
    p.connect_timeout_s = 0.3;
    auto t0 = Clock::now();
    try {
        JsonLinesArm arm("127.0.0.1", fake.listener.port(), p);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no answer to hello"), std::string::npos) << e.what();
    }
    release = true;
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 3.0);
}

TEST(JsonLinesArm, TheArmsRefusalIsReported) {
    FakeServer fake([](net::TcpSocket& s) {
        answerHello(s);
        std::string line;
        for (int i = 0; i < 200; ++i) {
            s.sendAll(stateLine(0, false), 1.0);
            if (s.readLine(line, 0.01) == net::TcpSocket::Read::Ok && line.find("move") != std::string::npos)
                s.sendAll("{\"ok\":false,\"error\":\"joint 3 at its limit\"}\n", 1.0);
        }
    });
    JsonLinesArm arm("127.0.0.1", fake.listener.port(), fastParams());
    arm.execute(smallSquare());
    ASSERT_TRUE(waitUntil([&] { return !arm.fault().empty(); }, 2.0));
    EXPECT_NE(arm.fault().find("joint 3 at its limit"), std::string::npos) << arm.fault();
    EXPECT_FALSE(arm.busy());
    EXPECT_TRUE(arm.connected());
}

namespace {

void putDouble(std::string& p, size_t offset, double v) {
    uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    for (int i = 7; i >= 0; --i) p[offset + size_t(7 - i)] = char((u >> (8 * i)) & 0xff);
}

// A UR real-time packet (1108 bytes, CB3 3.x) with the tool at (x, y, z) and rotation vector rz.
std::string urPacket(double x, double y, double z, double rz, double speed) {
    std::string p(1108, '\0');
    uint32_t n = uint32_t(p.size());
    p[0] = char(n >> 24), p[1] = char(n >> 16), p[2] = char(n >> 8), p[3] = char(n);
    putDouble(p, 444, x), putDouble(p, 452, y), putDouble(p, 460, z), putDouble(p, 484, rz);
    putDouble(p, 492, speed);
    return p;
}

}  // namespace

TEST(UrArm, ParsesTheRealtimeStream) {
    ArmState s;
    double speed = 0;
    ASSERT_TRUE(parseUrRealtime(urPacket(0.1, -0.2, 0.3, 0.5, 0.05), s, speed));
    EXPECT_NEAR(s.position_m.x(), 0.1, 1e-12);
    EXPECT_NEAR(s.position_m.y(), -0.2, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(s.orientation).angle(), 0.5, 1e-9);
    EXPECT_TRUE(s.moving);
    std::string shortPacket = urPacket(0, 0, 0, 0, 0).substr(0, 200);
    EXPECT_FALSE(parseUrRealtime(shortPacket, s, speed));
    // Issue 41: a position no arm reaches (a unit error, garbage) is no state.
    EXPECT_FALSE(parseUrRealtime(urPacket(5e87, 0, 0.3, 0, 0), s, speed));
    EXPECT_FALSE(parseUrRealtime(urPacket(0, 0, kArmMaxReach_m + 1, 0, 0), s, speed));
    EXPECT_TRUE(parseUrRealtime(urPacket(3.5, 0, 0.3, 0, 0), s, speed));  // a long arm's reach
}

TEST(UrArm, ScriptCarriesTheMotionAndTheWatchdog) {
    DriverParams p;
    std::string script = urMotionScript(smallSquare(), p);
    EXPECT_NE(script.find("movel(p[-0.020000, 0.000000, 0.380000, tool[3], tool[4], tool[5]], a=0.250000, v=0.200000)"),
              std::string::npos)
        << script;
    EXPECT_NE(script.find("read_output_integer_register(24)"), std::string::npos);
    EXPECT_NE(script.find("halt"), std::string::npos);
    EXPECT_NE(urHeartbeatScript(24, 7).find("write_output_integer_register(24, 7)"), std::string::npos);
}

TEST(UrArm, DrivesAFakeControllerAndStopsWhenItsStreamDies) {
    net::TcpListener secondary("127.0.0.1", 0), realtime("127.0.0.1", 0);
    std::mutex m;
    std::string scripts;
    std::atomic<bool> done{false};
    std::thread sec([&] {
        net::TcpSocket s = secondary.accept(3.0);
        std::string line;
        while (!done && s.isOpen()) {
            if (s.readLine(line, 0.05) == net::TcpSocket::Read::Ok) {
                std::lock_guard lock(m);
                scripts += line + "\n";
            }
        }
    });
    std::thread rt([&] {
        net::TcpSocket s = realtime.accept(3.0);
        for (int i = 0; i < 60 && s.isOpen(); ++i) {  // 125 Hz for about half a second, then the stream dies
            s.sendAll(urPacket(0.0, 0.0, 0.4, 0.0, 0.0), 1.0);
            std::this_thread::sleep_for(std::chrono::milliseconds(8));
        }
    });
    {
        UrArm arm("127.0.0.1", secondary.port(), realtime.port(), fastParams());
        EXPECT_NEAR(arm.state().position_m.z(), 0.4, 1e-12);
        EXPECT_THROW(arm.execute(squarePath({0, 0, 0.4}, 3.0, 0.1)), Error);
        arm.execute(smallSquare());
        ASSERT_TRUE(waitUntil([&] { return !arm.connected(); }, 3.0));
        EXPECT_FALSE(arm.busy());
        EXPECT_NE(arm.fault().find("dropped"), std::string::npos) << arm.fault();
    }
    done = true;
    sec.join();
    rt.join();
    std::lock_guard lock(m);
    EXPECT_NE(scripts.find("def heft_motion():"), std::string::npos);
    EXPECT_NE(scripts.find("sec heft_heartbeat():"), std::string::npos);
    EXPECT_EQ(scripts.find("p[-1.5"), std::string::npos) << "the refused command must not be sent";
}
