#include "app/common.h"

#include <unistd.h>

#include <iostream>

namespace heft::app {

void applySettings(hw::Settings& s, const Args& args) {
    auto& reg = s.registry();
    if (args.has("seed")) reg.set("sim.seed", args.get("seed", ""));
    if (args.has("textures")) reg.set("sim.textures", args.get("textures", ""));
    if (args.has("scene")) reg.set("sim.scene", args.get("scene", ""));
    if (args.has("mode")) reg.set("stereo.mode", args.get("mode", ""));
    for (const auto& a : args.assignments()) reg.setAssignment(a);
    s.stereo.validate();
    s.sift.validate();
    s.recog.validate();
}

std::set<std::string> pipelineOptions(std::set<std::string> more) {
    more.insert({"seed", "textures", "scene", "mode"});
    return more;
}

nlohmann::json featureJson(const StereoFeature& f) {
    return {{"xl", f.left.pt.x},
            {"yl", f.left.pt.y},
            {"xr", f.xRight},
            {"yr", f.right.pt.y},
            {"X", f.position_m.x()},
            {"Y", f.position_m.y()},
            {"Z", f.position_m.z()},
            {"angle", f.left.angle},
            {"size", f.left.size},
            {"descriptor_distance", f.descriptorDistance},
            {"orientation_difference", f.orientationDifference}};
}

void progress(const std::string& line) {
    static bool tty = isatty(STDERR_FILENO);
    if (tty) std::cerr << '\r' << line << "\x1b[K" << std::flush;
    else std::cerr << line << '\n';
}

void progressDone() {
    if (isatty(STDERR_FILENO)) std::cerr << '\n';
}

nlohmann::json settingsJson(hw::Settings& settings) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& p : settings.registry().list()) j[p.name] = settings.registry().get(p.name);
    return j;
}

}  // namespace heft::app
