#include "hw/arm_drivers/ur_arm.h"

#include "core/error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace heft::hw {

namespace {

constexpr double kSendTimeout_s = 0.2;
constexpr size_t kToolVectorOffset = 444;  // "Tool vector actual", 6 doubles (x y z rx ry rz)
constexpr size_t kTcpSpeedOffset = 492;    // "TCP speed actual", 6 doubles
constexpr size_t kMinPacket = 540, kMaxPacket = 4096;

double bigEndianDouble(const char* p) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | uint8_t(p[i]);
    double d;
    std::memcpy(&d, &v, sizeof d);
    return d;
}

uint32_t bigEndianU32(const char* p) {
    return (uint32_t(uint8_t(p[0])) << 24) | (uint32_t(uint8_t(p[1])) << 16) | (uint32_t(uint8_t(p[2])) << 8) |
           uint32_t(uint8_t(p[3]));
}

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6f", v);
    return b;
}

}  // namespace

std::string urMotionScript(const MotionCommand& c, const DriverParams& p) {
    std::string r = std::to_string(p.ur_heartbeat_register);
    std::string s = "def heft_motion():\n";
    s += "  global heft_beat = read_output_integer_register(" + r + ")\n";
    s += "  thread heft_watchdog():\n";
    s += "    while True:\n";
    s += "      sleep(" + num(p.watchdog_s) + ")\n";
    s += "      beat = read_output_integer_register(" + r + ")\n";
    s += "      if beat == heft_beat:\n";
    s += "        textmsg(\"Heft: no heartbeat for " + num(p.watchdog_s) + " s, stopping\")\n";
    s += "        halt\n";
    s += "      end\n";
    s += "      heft_beat = beat\n";
    s += "    end\n";
    s += "  end\n";
    s += "  watchdog = run heft_watchdog()\n";
    s += "  tool = get_actual_tcp_pose()\n";
    for (size_t i = 0; i < c.waypoints_m.size(); ++i) {
        const auto& w = c.waypoints_m[i];
        // The tool's orientation: held, or the command's as a UR rotation vector (axis x angle).
        std::string rot = "tool[3], tool[4], tool[5]";
        if (!c.orientations.empty()) {
            Eigen::AngleAxisd aa(c.orientations[i].normalized());
            Eigen::Vector3d rv = aa.axis() * aa.angle();
            rot = num(rv.x()) + ", " + num(rv.y()) + ", " + num(rv.z());
        }
        s += "  movel(p[" + num(w.x()) + ", " + num(w.y()) + ", " + num(w.z()) + ", " + rot + "], a=" +
             num(c.acceleration_mps2) + ", v=" + num(c.speed_mps) + ")\n";
    }
    s += "  kill watchdog\n";
    s += "end\n";
    return s;
}

std::string urHeartbeatScript(int reg, int64_t count) {
    // A secondary program runs beside the motion program without interrupting it.
    return "sec heft_heartbeat():\n  write_output_integer_register(" + std::to_string(reg) + ", " +
           std::to_string(count % 1000000) + ")\nend\n";
}

std::string urStopScript(double a) { return "def heft_stop():\n  stopl(" + num(a) + ")\nend\n"; }

bool parseUrRealtime(const std::string& packet, ArmState& out, double& speed) {
    if (packet.size() < kMinPacket || packet.size() > kMaxPacket) return false;
    if (bigEndianU32(packet.data()) != packet.size()) return false;
    double v[6], w[6];
    for (int i = 0; i < 6; ++i) {
        v[i] = bigEndianDouble(packet.data() + kToolVectorOffset + 8 * i);
        w[i] = bigEndianDouble(packet.data() + kTcpSpeedOffset + 8 * i);
        if (!std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
    }
    out.position_m = {v[0], v[1], v[2]};
    if (!(out.position_m.norm() <= kArmMaxReach_m)) return false;
    Eigen::Vector3d rv(v[3], v[4], v[5]);
    double angle = rv.norm();
    out.orientation = angle > 1e-12 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rv / angle))
                                    : Eigen::Quaterniond::Identity();
    speed = Eigen::Vector3d(w[0], w[1], w[2]).norm();
    out.moving = speed > 1e-3;
    return true;
}

UrArm::UrArm(const std::string& host, int secondaryPort, int realtimePort, const DriverParams& params)
    : NetworkArm("UR arm " + host, params) {
    script_ = net::TcpSocket::connect(host, secondaryPort, params.connect_timeout_s);
    realtime_ = net::TcpSocket::connect(host, realtimePort, params.connect_timeout_s);
    // The first state must arrive and parse, or this is not a UR controller.
    std::string head, body;
    if (realtime_.readExact(head, 4, params.connect_timeout_s) != net::TcpSocket::Read::Ok)
        throw Error(host + ":" + std::to_string(realtimePort) + ": no real-time state within " +
                    std::to_string(params.connect_timeout_s) + " s (not a UR controller?)");
    uint32_t n = bigEndianU32(head.data());
    if (n < kMinPacket || n > kMaxPacket ||
        realtime_.readExact(body, n - 4, params.connect_timeout_s) != net::TcpSocket::Read::Ok)
        throw Error(host + ":" + std::to_string(realtimePort) + ": the real-time stream is not a UR state (length " +
                    std::to_string(n) + ")");
    ArmState s;
    double speed;
    if (!parseUrRealtime(head + body, s, speed))
        throw Error(host + ":" + std::to_string(realtimePort) + ": the first real-time state does not parse");
    onState(s);
    startIo();
}

UrArm::~UrArm() { stopIo(); }

bool UrArm::pollState(double timeout_s) {
    for (;;) {
        std::string head, body;
        auto r = realtime_.readExact(head, 4, timeout_s);
        if (r == net::TcpSocket::Read::Timeout) return true;
        if (r == net::TcpSocket::Read::Closed) return false;
        uint32_t n = bigEndianU32(head.data());
        ArmState s;
        double speed = 0;
        if (n < kMinPacket || n > kMaxPacket || realtime_.readExact(body, n - 4, 0.1) != net::TcpSocket::Read::Ok ||
            !parseUrRealtime(head + body, s, speed)) {
            std::lock_guard lock(sendMutex_);
            sendStop();
            onFault("the UR real-time stream sent garbage (packet length " + std::to_string(n) + "); stopped the arm");
            realtime_.close();
            return true;
        }
        onState(s);
        timeout_s = 0;
    }
}

bool UrArm::sendHeartbeat() { return script_.sendAll(urHeartbeatScript(params().ur_heartbeat_register, ++beats_), kSendTimeout_s); }

bool UrArm::sendMotion(const MotionCommand& c) { return script_.sendAll(urMotionScript(c, params()), kSendTimeout_s); }

bool UrArm::sendStop() { return script_.sendAll(urStopScript(params().max_acceleration_mps2), kSendTimeout_s); }

}  // namespace heft::hw
