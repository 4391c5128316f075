#include "hw/session/next_grasp.h"

#include "core/recog/object_model.h"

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

std::optional<sim::GraspAngles> nextAllSidesGrasp(const sim::SimParams& sim, const db::ObjectDatabase& database,
                                                  const std::string& object) {
    if (sim.grasp_yaw_deg != 0 || sim.grasp_pitch_deg != 0) return std::nullopt;
    std::vector<sim::GraspAngles> taught;
    for (const auto& s : database.sessions(false)) {
        if (s.kind != SessionKind::ObjectTeaching || s.object != object) continue;
        auto params = nlohmann::json::parse(s.parameters, nullptr, false);
        if (!params.is_object()) params = nlohmann::json::object();
        taught.push_back({angleIn(params, "sim.grasp_yaw_deg"), angleIn(params, "sim.grasp_pitch_deg")});
    }
    auto same = [](double a, double b) { return std::abs(std::remainder(a - b, 360.0)) < 1e-6; };
    for (const auto& g : sim::kAllSidesGrasps) {
        if (g.pitch_deg != 0 && sim.object != "cube") continue;
        bool seen = false;
        for (const auto& t : taught) seen = seen || (same(t.yaw_deg, g.yaw_deg) && same(t.pitch_deg, g.pitch_deg));
        if (!seen) return g;
    }
    return std::nullopt;
}

std::string graspsNote(const db::ObjectDatabase& database, const std::string& object, const RecognitionParams& recog) {
    db::ObjectFeatureSet set = database.objectFeatures();
    const ObjectModelParams params = ObjectModelParams::from(recog);
    std::map<int, ObjectModelReport> perObject;
    placeInObjectFrame(set, params, &perObject);
    for (size_t i = 0; i < set.objectNames.size(); ++i)
        if (set.objectNames[i] == object) return describeGrasps(perObject[int(i)], params);
    return {};
}

}  // namespace heft::hw
