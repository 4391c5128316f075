#include "app/common.h"

#include <unistd.h>

#include "core/error.h"
#include "core/io/json_strict.h"
#include "core/io/json_text.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

namespace heft::app {

void applySettings(hw::Settings& s, const Args& args, const std::vector<std::pair<std::string, std::string>>& shorthands) {
    auto& reg = s.registry();
    // A stored session's parameters first (--params FILE), then the shorthands, then every --set:
    // each later one wins; the rules between parameters are checked once all are in.
    if (args.has("params")) {
        std::string path = args.get("params", "");
        reg.setFromJson(readParamsFile(path), path);
    }
    std::vector<std::string> assignments;
    if (args.has("seed")) assignments.push_back("sim.seed=" + args.get("seed", ""));
    if (args.has("textures")) assignments.push_back("sim.textures=" + args.get("textures", ""));
    if (args.has("scene")) assignments.push_back("sim.scene=" + args.get("scene", ""));
    if (args.has("mode")) assignments.push_back("stereo.mode=" + args.get("mode", ""));
    if (args.has("motion")) assignments.push_back("sim.motion=" + args.get("motion", ""));
    for (const auto& [option, parameter] : shorthands) {
        if (!args.has(option)) continue;
        const std::string assignment = parameter + "=" + args.get(option, "");
        try {
            hw::Settings probe;  // the registry's own check, said under the option the user typed
            probe.registry().setAssignment(assignment);
        } catch (const Error& e) {
            throw Error("--" + option + " (" + parameter + "): " + e.what());
        }
        assignments.push_back(assignment);
    }
    for (const auto& a : args.assignments()) assignments.push_back(a);
    reg.setAssignments(assignments);
    s.validate();  // every group, before any work
}

std::string readParamsFile(const std::string& path) {
    if (!std::filesystem::is_regular_file(path))
        throw Error(path + (std::filesystem::exists(path) ? ": not a file" : ": no such parameters file"));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot read the parameters file");
    std::ostringstream text;
    text << in.rdbuf();
    // `heft params --json` writes a list of {name, value, ...}; a session stores {name: value}.
    std::optional<nlohmann::json> parsed = parseJsonStrict(text.str(), path);
    if (!parsed) throw Error(path + ": not JSON (expected `heft params --json` output or {\"name\": \"value\"})");
    const nlohmann::json& doc = *parsed;
    if (doc.is_array()) {
        nlohmann::json values = nlohmann::json::object();
        for (const auto& p : doc) {
            if (!p.is_object() || !p.contains("name") || !p["name"].is_string() || !p.contains("value"))
                throw Error(path + ": each entry of the list needs a name and a value");
            const std::string name = p["name"].get<std::string>();
            if (values.contains(name)) throw Error(path + ": the parameter '" + name + "' is listed twice");
            values[name] = p["value"];
        }
        return values.dump();
    }
    if (doc.is_object() && doc.contains("parameters")) {
        const auto& p = doc["parameters"];
        if (p.is_string()) return p.get<std::string>();  // an exported session stores them as text
        if (p.is_object()) return p.dump();
    }
    return text.str();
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

namespace {
int gStep = 0, gSteps = 0;
bool jsonLines() {
    static const bool on = [] {
        const char* v = std::getenv("HEFT_PROGRESS");
        return v && std::string(v) == "jsonl";
    }();
    return on;
}
}  // namespace

void progressStep(int step, int steps) { gStep = step, gSteps = steps; }

void progress(const std::string& line) {
    if (jsonLines()) {
        nlohmann::json j = {{"progress", line}, {"step", gStep}, {"steps", gSteps}};
        std::cerr << jsonText(j, -1) << '\n';
        return;
    }
    static bool tty = isatty(STDERR_FILENO);
    if (tty) std::cerr << '\r' << line << "\x1b[K" << std::flush;
    else std::cerr << line << '\n';
}

void note(const std::string& line) {
    if (jsonLines()) {
        std::cerr << jsonText(nlohmann::json{{"note", line}}, -1) << '\n';
        return;
    }
    static bool tty = isatty(STDERR_FILENO);
    std::cerr << (tty ? "\r" : "") << line << (tty ? "\x1b[K\n" : "\n") << std::flush;
}

void progressDone() {
    if (!jsonLines() && isatty(STDERR_FILENO)) std::cerr << '\n';
}

}  // namespace heft::app
