#include "hw/arm_drivers/jsonl_arm_protocol.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

namespace heft::hw {

namespace {

using nlohmann::json;

// A JSON array of n finite numbers, or nothing.
std::optional<std::vector<double>> numbers(const json& j, size_t n) {
    if (!j.is_array() || j.size() != n) return std::nullopt;
    std::vector<double> v;
    for (const auto& x : j) {
        if (!x.is_number()) return std::nullopt;
        double d = x.get<double>();
        if (!std::isfinite(d)) return std::nullopt;
        v.push_back(d);
    }
    return v;
}

std::optional<double> finiteNumber(const json& j, const char* key) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_number()) return std::nullopt;
    double d = it->get<double>();
    return std::isfinite(d) ? std::optional(d) : std::nullopt;
}

std::string text(const json& j, const char* key) {
    auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string excerpt(const std::string& line) {
    std::string s = line.substr(0, 80);
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return s;
}

}  // namespace

ArmRequest parseArmRequest(const std::string& line, double defaultAcceleration_mps2) {
    ArmRequest r;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded()) return r.error = "not JSON: '" + excerpt(line) + "'", r;
    if (!j.is_object()) return r.error = "a message is a JSON object with a \"cmd\"", r;
    if (auto id = j.find("id"); id != j.end()) r.idJson = id->dump(-1, ' ', false, json::error_handler_t::replace);
    auto cmd = j.find("cmd");
    if (cmd == j.end() || !cmd->is_string()) return r.error = "\"cmd\" must be a string", r;
    const std::string c = cmd->get<std::string>();
    if (c == "hello") {
        r.protocol = text(j, "protocol");
        r.kind = ArmRequest::Kind::Hello;
    } else if (c == "heartbeat") {
        r.kind = ArmRequest::Kind::Heartbeat;
    } else if (c == "stop") {
        r.kind = ArmRequest::Kind::Stop;
    } else if (c == "move") {
        auto w = j.find("waypoints");
        if (w == j.end() || !w->is_array() || w->empty() || w->size() > 10000)
            return r.error = "move: \"waypoints\" must be a list of 1 to 10000 [x,y,z] in metres", r;
        for (const auto& p : *w) {
            auto v = numbers(p, 3);
            if (!v) return r.error = "move: each waypoint is [x,y,z], three finite numbers in metres", r;
            r.motion.waypoints_m.emplace_back((*v)[0], (*v)[1], (*v)[2]);
        }
        // Optional: the tool's orientation at each waypoint, turned smoothly along each segment.
        if (auto o = j.find("orientations_wxyz"); o != j.end()) {
            if (!o->is_array() || o->size() != r.motion.waypoints_m.size())
                return r.error = "move: \"orientations_wxyz\" must hold one [w,x,y,z] per waypoint", r;
            for (const auto& q : *o) {
                auto v = numbers(q, 4);
                if (!v) return r.error = "move: each orientation is [w,x,y,z], four finite numbers", r;
                Eigen::Quaterniond quat((*v)[0], (*v)[1], (*v)[2], (*v)[3]);
                if (std::abs(quat.norm() - 1) > 1e-3) return r.error = "move: an orientation is not a unit quaternion", r;
                r.motion.orientations.push_back(quat.normalized());
            }
        }
        auto speed = finiteNumber(j, "speed_mps");
        if (!speed) return r.error = "move: \"speed_mps\" must be a finite number", r;
        r.motion.speed_mps = *speed;
        r.motion.acceleration_mps2 = defaultAcceleration_mps2;
        if (j.contains("acceleration_mps2")) {
            auto a = finiteNumber(j, "acceleration_mps2");
            if (!a) return r.error = "move: \"acceleration_mps2\" must be a finite number", r;
            r.motion.acceleration_mps2 = *a;
        }
        r.kind = ArmRequest::Kind::Move;
    } else {
        r.error = "unknown command '" + excerpt(c) + "'";
    }
    return r;
}

ArmReport parseArmReport(const std::string& line) {
    ArmReport r;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return r.error = "garbage (not a JSON object): '" + excerpt(line) + "'", r;
    if (auto s = j.find("state"); s != j.end()) {
        if (!s->is_object()) return r.error = "\"state\" is not an object", r;
        auto p = s->contains("position_m") ? numbers((*s)["position_m"], 3) : std::nullopt;
        if (!p) return r.error = "a state's position_m must be three finite numbers", r;
        if (!(std::hypot((*p)[0], (*p)[1], (*p)[2]) <= kArmMaxReach_m)) {
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "a state whose position_m [%.4g, %.4g, %.4g] is farther than %g m from the arm's base "
                          "(no arm reaches that far: wrong units?)",
                          (*p)[0], (*p)[1], (*p)[2], kArmMaxReach_m);
            return r.error = buf, r;
        }
        r.state.position_m = {(*p)[0], (*p)[1], (*p)[2]};
        if (s->contains("orientation_wxyz")) {
            auto q = numbers((*s)["orientation_wxyz"], 4);
            if (!q) return r.error = "a state's orientation_wxyz must be four finite numbers", r;
            Eigen::Quaterniond o((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
            if (std::abs(o.norm() - 1) > 1e-3) return r.error = "a state's orientation_wxyz is not a unit quaternion", r;
            r.state.orientation = o.normalized();
        }
        if (auto m = s->find("moving"); m != s->end()) {
            if (!m->is_boolean()) return r.error = "a state's \"moving\" must be true or false", r;
            r.state.moving = m->get<bool>();
        }
        r.kind = ArmReport::Kind::State;
        return r;
    }
    auto ok = j.find("ok");
    if (ok == j.end()) return r.kind = ArmReport::Kind::Other, r;
    if (!ok->is_boolean()) return r.error = "\"ok\" must be true or false", r;
    if (ok->get<bool>()) {
        r.kind = ArmReport::Kind::Accepted;
        r.arm = text(j, "arm");
        r.role = j.contains("role") ? text(j, "role") : "control";
    } else {
        r.kind = ArmReport::Kind::Refused;
        r.error = j.contains("error") ? excerpt(text(j, "error")) : "no reason given";
        if (r.error.empty()) r.error = "no reason given";
    }
    return r;
}

std::string armAnswer(bool ok, const std::string& error, const std::optional<std::string>& idJson) {
    json a = {{"ok", ok}};
    if (!ok) a["error"] = error;
    if (idJson) a["id"] = json::parse(*idJson, nullptr, false);
    return a.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string armHelloAnswer(const std::string& arm, const std::string& role) {
    return json{{"ok", true}, {"arm", arm}, {"role", role}}.dump();
}

std::string armStateReport(double t_s, const ArmState& s, bool moving) {
    const auto& q = s.orientation;
    return json{{"state",
                 {{"t", t_s},
                  {"position_m", {s.position_m.x(), s.position_m.y(), s.position_m.z()}},
                  {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                  {"moving", moving}}}}
        .dump();
}

}  // namespace heft::hw
