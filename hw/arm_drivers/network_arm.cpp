#include "hw/arm_drivers/network_arm.h"

#include "core/error.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/arm_drivers/ur_arm.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace heft::hw {

double plannedDuration(const MotionCommand& c, const Eigen::Vector3d& from) {
    double t = 0;
    Eigen::Vector3d at = from;
    const double v = c.speed_mps, a = c.acceleration_mps2;
    for (const auto& w : c.waypoints_m) {
        double l = (w - at).norm();
        // Trapezoid: accelerate, cruise, decelerate; a triangle when too short to reach the speed.
        t += l >= v * v / a ? l / v + v / a : 2 * std::sqrt(l / a);
        at = w;
    }
    return t;
}

double NetworkArm::now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

NetworkArm::NetworkArm(std::string name, DriverParams params)
    : name_(std::move(name)), params_(params), limits_(params.limits()) {
    params_.validate();
}

NetworkArm::~NetworkArm() = default;

void NetworkArm::startIo() {
    lastState_s_ = now();
    running_ = true;
    io_ = std::thread([this] { ioLoop(); });
}

bool NetworkArm::waitForFirstState(double timeout_s) const {
    double end = now() + timeout_s;
    for (;;) {
        {
            std::lock_guard lock(stateMutex_);
            if (history_.size() > 0) return true;
        }
        if (now() > end || !connected_) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

void NetworkArm::stopIo() {
    if (busy_ && connected_) {
        std::lock_guard lock(sendMutex_);
        sendStop();  // a driver that goes away leaves the arm standing
    }
    running_ = false;
    if (io_.joinable()) io_.join();
}

void NetworkArm::ioLoop() {
    double nextBeat = now();
    while (running_) {
        if (!connected_) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            continue;
        }
        double t = now();
        if (t >= nextBeat) {
            bool ok;
            {
                std::lock_guard lock(sendMutex_);
                ok = sendHeartbeat();
            }
            if (!ok) {
                onFault("the connection to the arm dropped (heartbeat not sent): the arm stops on its own watchdog");
                continue;
            }
            nextBeat = t + params_.heartbeat_s;
        }
        if (busy_ && t > moveDeadline_s_) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "the move did not finish within %.1f s (driver.move_time_factor x its planned time): stopped it",
                          moveDeadline_s_ - commandSent_s_);
            {
                std::lock_guard lock(sendMutex_);
                sendStop();
            }
            onRefused(buf);
        }
        if (!pollState(std::min(params_.heartbeat_s, 0.02))) {
            onFault("the connection to the arm dropped: motion stopped");
            continue;
        }
        double silent;
        {
            std::lock_guard lock(stateMutex_);
            silent = now() - lastState_s_;
        }
        if (silent > params_.watchdog_s) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "no state from the arm for %.2f s (watchdog %.2f s): stopping it", silent,
                          params_.watchdog_s);
            {
                std::lock_guard lock(sendMutex_);
                sendStop();
            }
            onFault(buf);
        }
    }
}

void NetworkArm::onState(ArmState s) {
    s.time_s = now();
    std::lock_guard lock(stateMutex_);
    history_.push(s);
    lastState_s_ = s.time_s;
    if (s.moving) motionSeen_ = true;
    // A command is done when the arm has moved and stands again (or never started within the
    // watchdog); it succeeded only if the arm stands at its last waypoint.
    if (busy_ && !s.moving && (motionSeen_ || s.time_s - commandSent_s_ > 2 * params_.watchdog_s)) {
        busy_ = false;
        double off = (s.position_m - target_m_).norm();
        if (off > params_.arrival_tolerance_m) {
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "the move ended %.1f mm from its last waypoint (driver.arrival_tolerance_m %.1f mm)%s",
                          off * 1e3, params_.arrival_tolerance_m * 1e3, motionSeen_ ? "" : ": the arm never moved");
            fault_ = buf;
        }
    }
}

void NetworkArm::onFault(const std::string& why) {
    {
        std::lock_guard lock(stateMutex_);
        if (fault_.empty() || connected_) fault_ = why;  // the first reason for a disconnect wins over a refusal
    }
    busy_ = false;
    connected_ = false;
}

void NetworkArm::onRefused(const std::string& why) {
    {
        std::lock_guard lock(stateMutex_);
        fault_ = why;
    }
    busy_ = false;
}

ArmState NetworkArm::state() const {
    std::lock_guard lock(stateMutex_);
    auto s = history_.latest();
    return s ? *s : ArmState{};
}

std::optional<ArmState> NetworkArm::stateAt(double t) const {
    std::lock_guard lock(stateMutex_);
    return history_.at(t - params_.latency_s);
}

std::string NetworkArm::fault() const {
    std::lock_guard lock(stateMutex_);
    return fault_;
}

void NetworkArm::execute(const MotionCommand& command) {
    if (std::string why = checkMotion(command, limits_); !why.empty())
        throw Error(name_ + ": command refused before sending: " + why);
    if (!connected_) throw Error(name_ + ": not connected (" + fault() + ")");
    {
        std::lock_guard lock(stateMutex_);
        fault_.clear();  // a refusal of the previous command is history
    }
    motionSeen_ = false;
    commandSent_s_ = now();
    {
        std::lock_guard lock(stateMutex_);
        target_m_ = command.waypoints_m.back();
        Eigen::Vector3d from = history_.latest() ? history_.latest()->position_m : command.waypoints_m.front();
        moveDeadline_s_ = commandSent_s_ + params_.move_time_factor * plannedDuration(command, from) + 2 * params_.watchdog_s;
    }
    busy_ = true;
    bool ok;
    {
        std::lock_guard lock(sendMutex_);
        ok = sendMotion(command);
    }
    if (!ok) {
        onFault("the connection dropped while sending a command");
        throw Error(name_ + ": the command could not be sent; the connection is closed");
    }
}

void NetworkArm::stop() {
    busy_ = false;
    if (!connected_) return;
    std::lock_guard lock(sendMutex_);
    if (!sendStop()) onFault("the connection dropped while sending stop");
}

std::unique_ptr<Arm> connectArm(const std::string& spec, const DriverParams& params) {
    auto colon = spec.find(':');
    std::string kind = spec.substr(0, colon), rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
    std::vector<std::string> parts;
    for (size_t start = 0; !rest.empty();) {
        size_t c = rest.find(':', start);
        parts.push_back(rest.substr(start, c == std::string::npos ? std::string::npos : c - start));
        if (c == std::string::npos) break;
        start = c + 1;
    }
    auto port = [&](const std::string& s) {
        try {
            size_t used = 0;
            int p = std::stoi(s, &used);
            if (used == s.size() && p > 0 && p < 65536) return p;
        } catch (const std::exception&) {
        }
        throw Error("--arm " + spec + ": '" + s + "' is not a TCP port");
    };
    if (kind == "jsonl" && parts.size() == 2) return std::make_unique<JsonLinesArm>(parts[0], port(parts[1]), params);
    if (kind == "ur" && parts.size() == 1) return std::make_unique<UrArm>(parts[0], 30002, 30003, params);
    if (kind == "ur" && parts.size() == 3)
        return std::make_unique<UrArm>(parts[0], port(parts[1]), port(parts[2]), params);
    throw Error("--arm " + spec + ": the forms are jsonl:HOST:PORT (Heft's JSON-lines protocol) and ur:HOST "
                "(Universal Robots, ports 30002/30003; ur:HOST:SECONDARY:REALTIME for others)");
}

}  // namespace heft::hw
