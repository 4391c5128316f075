// What a peer can send over the arm protocol, both ways: malformed requests are answered and the
// server keeps serving; several clients share the server (one controls); a silent client is
// dropped; the driver refuses states that are not finite or not rotations, a handshake that never
// comes however much else the peer says, and a move that acks but never arrives.
#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "hw/arm_drivers/jsonl_arm_server.h"
#include "hw/net/tcp_socket.h"
#include "arm_test_support.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <mutex>
#include <thread>

using namespace heft;
using namespace heft::hw;
using Clock = std::chrono::steady_clock;

namespace {

DriverParams fastParams() { return test::fastDriverParams(); }

using Server = test::ServedArm;

// A raw client: sends one line, returns the first answer that is not a state.
struct RawClient {
    explicit RawClient(int port) : s(net::TcpSocket::connect("127.0.0.1", port, 1.0)) {}
    nlohmann::json ask(const std::string& line) {
        if (!s.sendAll(line + "\n", 1.0)) return nullptr;
        std::string answer;
        auto end = Clock::now() + std::chrono::seconds(2);
        while (Clock::now() < end) {
            if (s.readLine(answer, 0.1) != net::TcpSocket::Read::Ok) continue;
            auto j = nlohmann::json::parse(answer, nullptr, false);
            if (j.is_object() && !j.contains("state")) return j;
        }
        return nullptr;
    }
    net::TcpSocket s;
};

const std::string kHello = std::string(R"({"cmd":"hello","protocol":")") + kArmProtocol + "\"}";
const std::string kMove = R"({"cmd":"move","id":3,"waypoints":[[0.1,0,0.4]],"speed_mps":0.05})";

}  // namespace

TEST(ArmProtocol, ParsersNeverThrowAndSayWhatIsWrong) {
    for (const char* line : {"", "null", "{}", "[]", "\"hello\"", "5", R"({"cmd":5})", R"({"cmd":null})",
                             R"({"cmd":"hello","protocol":7})", R"({"cmd":"move"})", R"({"cmd":"move","waypoints":[[1,2]]})",
                             R"({"cmd":"move","waypoints":[["a",0,0]],"speed_mps":1})",
                             R"({"cmd":"move","waypoints":[[0,0,0]],"speed_mps":"fast"})", "{\"cmd\":\"\xff\xfe\"}"}) {
        ArmRequest r;
        ASSERT_NO_THROW(r = parseArmRequest(line, 0.25)) << line;
        if (r.kind == ArmRequest::Kind::Hello) {
            EXPECT_NE(r.protocol, kArmProtocol) << line;
        } else {
            EXPECT_EQ(r.kind, ArmRequest::Kind::Bad) << line;
            EXPECT_FALSE(r.error.empty()) << line;
        }
    }
    struct Case {
        const char* line;
        const char* expect;
    } reports[] = {
        {R"({"state":{"position_m":[0,0,"x"]}})", "three finite numbers"},
        {R"({"state":{"position_m":[0,0,1e999]}})", "garbage"},
        {R"({"state":{"position_m":[0,0,0.3],"orientation_wxyz":[2,0,0,0]}})", "not a unit quaternion"},
        {R"({"state":{"position_m":[0,0,0.3],"orientation_wxyz":[1,0,0]}})", "four finite numbers"},
        {R"({"state":{"position_m":[0,0,0.3],"moving":"yes"}})", "true or false"},
        {R"({"ok":"yes"})", "true or false"},
        {"\x01 PROTOCOL ERROR", "garbage"},
    };
    for (const auto& c : reports) {
        ArmReport r = parseArmReport(c.line);
        EXPECT_EQ(r.kind, ArmReport::Kind::Bad) << c.line;
        EXPECT_NE(r.error.find(c.expect), std::string::npos) << c.line << ": " << r.error;
    }
    EXPECT_EQ(parseArmReport(R"({"state":{"position_m":[0,0,0.3],"orientation_wxyz":[1,0,0,0]}})").kind,
              ArmReport::Kind::State);
}

TEST(ArmServer, AnswersMalformedLinesAndKeepsServing) {
    Server served;
    RawClient c(served.server.port());
    for (const char* bad : {R"({"cmd":5})", "null", "{}", "\"hello\"", R"({"cmd":"hello","protocol":5})", "]]]"}) {
        auto a = c.ask(bad);
        ASSERT_TRUE(a.is_object()) << "no answer to " << bad << ": the server died?";
        EXPECT_EQ(a.value("ok", true), false) << bad;
        EXPECT_TRUE(a.contains("error")) << bad;
    }
    auto hello = c.ask(kHello);
    EXPECT_EQ(hello.value("ok", false), true) << hello.dump();
    EXPECT_EQ(hello.value("role", ""), "control");
    auto move = c.ask(kMove);
    EXPECT_EQ(move.value("ok", false), true) << move.dump();
    EXPECT_EQ(move.value("id", 0), 3);
}

TEST(ArmServer, OneClientControlsTheOthersObserveAndMayStop) {
    Server served;
    RawClient a(served.server.port()), b(served.server.port());
    EXPECT_EQ(a.ask(kHello).value("role", ""), "control");
    EXPECT_EQ(b.ask(kHello).value("role", ""), "observe");
    auto refused = b.ask(kMove);
    EXPECT_EQ(refused.value("ok", true), false);
    EXPECT_NE(refused.value("error", "").find("busy"), std::string::npos) << refused.dump();
    EXPECT_EQ(b.ask(R"({"cmd":"stop"})").value("ok", false), true);
    EXPECT_EQ(a.ask(kMove).value("ok", false), true);
    // The controller leaves: control is free for the observer.
    a.s.close();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(b.ask(kMove).value("ok", false), true);
}

TEST(ArmServer, ASilentClientIsDroppedAndCannotLockOthersOut) {
    Server served;
    net::TcpSocket silent = net::TcpSocket::connect("127.0.0.1", served.server.port(), 1.0);
    // Another client is served at once, silent one or not.
    JsonLinesArm arm("127.0.0.1", served.server.port(), fastParams());
    EXPECT_TRUE(arm.connected());
    std::string line;
    auto t0 = Clock::now();
    net::TcpSocket::Read r = net::TcpSocket::Read::Timeout;
    while (r != net::TcpSocket::Read::Closed && Clock::now() - t0 < std::chrono::seconds(3)) r = silent.readLine(line, 0.1);
    EXPECT_EQ(r, net::TcpSocket::Read::Closed) << "the silent client must be dropped after driver.client_idle_s";
}

TEST(JsonLinesArmDriver, AHandshakeBuriedInOtherLinesHasOneDeadline) {
    net::TcpListener listener("127.0.0.1", 0);
    std::atomic<bool> release{false};
    std::thread peer([&] {
        net::TcpSocket s = listener.accept(3.0);
        while (!release && s.isOpen()) {
            s.sendAll("{\"note\":\"not an answer\"}\n", 0.5);
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    });
    DriverParams p = fastParams();
    p.connect_timeout_s = 0.3;
    auto t0 = Clock::now();
    EXPECT_THROW(JsonLinesArm("127.0.0.1", listener.port(), p), Error);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.5);
    release = true;
    peer.join();
}

TEST(JsonLinesArmDriver, AMoveThatIsAckedButNeverMadeFails) {
    net::TcpListener listener("127.0.0.1", 0);
    std::atomic<bool> release{false};
    std::thread peer([&] {
        net::TcpSocket s = listener.accept(3.0);
        std::string line;
        s.readLine(line, 2.0);
        s.sendAll(armHelloAnswer("lazy", "control") + "\n", 1.0);
        ArmState st;
        st.position_m = {0, 0, 0.3};
        while (!release && s.isOpen()) {
            s.sendAll(armStateReport(0, st, false) + "\n", 0.5);
            if (s.readLine(line, 0.01) == net::TcpSocket::Read::Ok && line.find("move") != std::string::npos)
                s.sendAll(armAnswer(true, "") + "\n", 0.5);
        }
    });
    {
        JsonLinesArm arm("127.0.0.1", listener.port(), fastParams());
        arm.execute(squarePath({0, 0, 0.4}, 0.04, 0.2));
        auto end = Clock::now() + std::chrono::seconds(3);
        while (arm.busy() && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        EXPECT_FALSE(arm.busy());
        EXPECT_NE(arm.fault().find("never moved"), std::string::npos) << arm.fault();
    }
    release = true;
    peer.join();
}

TEST(JsonLinesArmDriver, PlannedDurationFollowsSpeedAndAcceleration) {
    MotionCommand m;
    m.waypoints_m = {{1, 0, 0}};
    m.speed_mps = 0.1, m.acceleration_mps2 = 0.1;
    EXPECT_NEAR(plannedDuration(m, {0, 0, 0}), 11.0, 1e-9);  // 10 s cruising + 1 s of ramps
    m.waypoints_m = {{0.01, 0, 0}};
    EXPECT_NEAR(plannedDuration(m, {0, 0, 0}), 2 * std::sqrt(0.1), 1e-9);  // too short to reach the speed
}
