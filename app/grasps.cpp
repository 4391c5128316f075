#include "app/grasps.h"

#include "core/error.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace heft::app {

std::string allSidesGraspList() {
    std::string out;
    for (const auto& g : hw::sim::kAllSidesGrasps) {
        char t[32];
        if (g.pitch_deg != 0) std::snprintf(t, sizeof t, "%g/%g", g.yaw_deg, g.pitch_deg);
        else std::snprintf(t, sizeof t, "%g", g.yaw_deg);
        if (!out.empty()) out += ',';
        out += t;
    }
    return out;
}

std::string Grasp::text() const { return hw::sim::graspText({yaw, pitch}); }

std::vector<double> anglesFrom(const std::string& text, const char* option) {
    std::vector<double> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        try {
            size_t used = 0;
            double v = std::stod(item, &used);
            if (used != item.size() || !std::isfinite(v) || std::abs(v) > 360) throw std::invalid_argument(item);
            out.push_back(v);
        } catch (const std::exception&) {
            throw Error(std::string("--") + option + ": '" + item + "' is not an angle in degrees (-360..360)");
        }
    }
    if (out.empty()) throw Error(std::string("--") + option + " needs at least one angle");
    return out;
}

std::vector<Grasp> graspsFrom(const std::string& list, const hw::sim::SimParams& sim) {
    std::vector<Grasp> grasps;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, ',');) {
        if (item.empty()) throw Error("--grasps '" + list + "': an empty grasp between two commas");
        const size_t slash = item.find('/');
        Grasp g{anglesFrom(item.substr(0, slash), "grasps").at(0),
                slash == std::string::npos ? 0.0 : anglesFrom(item.substr(slash + 1), "grasps").at(0)};
        hw::sim::SimParams held = sim;
        held.grasp_yaw_deg = g.yaw, held.grasp_pitch_deg = g.pitch;
        try {
            held.validate();
        } catch (const Error& e) {
            throw Error("--grasps '" + item + "': " + e.what());
        }
        grasps.push_back(g);
    }
    if (grasps.empty()) throw Error("--grasps needs at least one grasp");
    return grasps;
}

}  // namespace heft::app
