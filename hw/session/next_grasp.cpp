#include "hw/session/next_grasp.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

namespace heft::hw {

namespace {

double angleIn(const nlohmann::json& params, const char* name) {
    auto it = params.find(name);
    if (it == params.end()) return 0;
    // Stored values are strings ("90"); an unreadable one says nothing about the grasp.
    try {
        return it->is_string() ? std::stod(it->get<std::string>()) : it->get<double>();
    } catch (const std::exception&) {
        return NAN;
    }
}

}  // namespace

std::optional<double> nextAllSidesGrasp_deg(const sim::SimParams& sim, const db::ObjectDatabase& database,
                                            const std::string& object) {
    if (sim.grasp_yaw_deg != 0 || sim.grasp_pitch_deg != 0) return std::nullopt;
    std::vector<double> taught;  // yaws of the sessions held level
    for (const auto& s : database.sessions(false)) {
        if (s.kind != SessionKind::ObjectTeaching || s.object != object) continue;
        auto params = nlohmann::json::parse(s.parameters, nullptr, false);
        if (!params.is_object()) params = nlohmann::json::object();
        if (angleIn(params, "sim.grasp_pitch_deg") == 0) taught.push_back(angleIn(params, "sim.grasp_yaw_deg"));
    }
    for (double yaw : sim::kAllSidesGraspYaws_deg) {
        bool seen = false;
        for (double t : taught) seen = seen || std::abs(std::remainder(t - yaw, 360.0)) < 1e-6;
        if (!seen) return yaw;
    }
    return std::nullopt;
}

}  // namespace heft::hw
