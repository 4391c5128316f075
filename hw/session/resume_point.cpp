#include "hw/session/resume_point.h"

#include "core/db/object_database.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace heft::hw {

namespace {

std::string metres(double m) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f m", m);
    return b;
}

// A stored session's parameter (the registry stores each value as its text); 0 when absent or not a number.
double storedNumber(const nlohmann::json& p, const char* name) {
    if (!p.is_object() || !p.contains(name)) return 0;
    if (p[name].is_number()) return p[name].get<double>();
    if (!p[name].is_string()) return 0;
    const std::string text = p[name].get<std::string>();
    double v = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    return ec == std::errc() && end == text.data() + text.size() ? v : 0;
}

}  // namespace

ResumePoint resumePoint(const db::ObjectDatabase& database, const std::string& object, const sim::SimParams& sim,
                        double pathLength_m) {
    ResumePoint at;
    // The interrupted sessions after the object's last complete one, oldest first.
    std::vector<db::SessionRecord> chain;
    for (auto& s : database.sessions(true)) {
        if (s.kind != SessionKind::ObjectTeaching || s.object != object) continue;
        if (s.complete()) chain.clear();
        else chain.push_back(std::move(s));
    }
    if (chain.empty()) {
        at.says = "'" + object + "' has no interrupted session: the " + sim.motion + " runs from its start";
        return at;
    }
    double reached_m = 0;
    int next = 0;
    for (const auto& s : chain) {
        nlohmann::json p = nlohmann::json::parse(s.parameters, nullptr, false);
        const std::string motion = p.is_object() && p.contains("sim.motion") && p["sim.motion"].is_string()
                                       ? p["sim.motion"].get<std::string>() : "square";
        const double speed = storedNumber(p, "sim.arm_speed_mps");
        if (motion != sim.motion || !(speed > 0)) {
            at.says = "the interrupted session " + std::to_string(s.id) + " ran the " + motion + " motion, this one the " +
                      sim.motion + ": the " + sim.motion + " runs from its start";
            return at;
        }
        const double yaw = storedNumber(p, "sim.grasp_yaw_deg"), pitch = storedNumber(p, "sim.grasp_pitch_deg");
        if (std::abs(yaw - sim.grasp_yaw_deg) > 1e-9 || std::abs(pitch - sim.grasp_pitch_deg) > 1e-9) {
            at.says = "the interrupted session " + std::to_string(s.id) + " held the object in another grasp: this grasp's " +
                      sim.motion + " runs from its start";
            return at;
        }
        // The simulated arm moves at constant speed from the session's first frame (time 0).
        double last_s = 0;
        for (const auto& snap : s.snapshots) last_s = std::max(last_s, snap.time_s), next = std::max(next, snap.number + 1);
        reached_m += speed * last_s;
    }
    if (reached_m >= pathLength_m - 1e-6) {
        at.says = "the interrupted sessions reached the end of the " + sim.motion + ": it runs from its start";
        return at;
    }
    at.distance_m = reached_m, at.nextSnapshot = next;
    for (const auto& s : chain) at.earlierSnapshots += int(s.snapshots.size());
    at.says = "goes on along the " + sim.motion + " from " + metres(reached_m) + " of its " + metres(pathLength_m) +
              " (snapshot " + std::to_string(next + 1) + " on, after the " + std::to_string(at.earlierSnapshots) +
              " of the interrupted sessions)";
    return at;
}

}  // namespace heft::hw
