// params: every parameter with its value, default, unit, limits and description (text or JSON).
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"

#include <iostream>

namespace heft::app {

namespace {

nlohmann::json limitsJson(const ParamLimits& l) {
    nlohmann::json j = nlohmann::json::object();
    if (!l.choices.empty()) {
        j["choices"] = l.choices;
        return j;
    }
    if (!l.bounded()) return j;
    if (l.min > -std::numeric_limits<double>::infinity()) j["min"] = l.min, j["min_exclusive"] = l.minExclusive;
    if (l.max < std::numeric_limits<double>::infinity()) j["max"] = l.max, j["max_exclusive"] = l.maxExclusive;
    if (l.zeroAllowed) j["zero_allowed"] = true;
    return j;
}

}  // namespace

int runParams(int argc, char** argv) {
    Args args = argsFor("params", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    const auto& list = settings.registry().list();
    if (args.has("json")) {
        nlohmann::json doc = nlohmann::json::array();
        for (const auto& p : list) {
            nlohmann::json entry = {{"name", p.name},   {"type", p.type},
                                    {"default", p.defaultValue}, {"unit", p.unit},
                                    {"value", settings.registry().get(p.name)}, {"description", p.description}};
            nlohmann::json limits = limitsJson(p.limits);
            if (limits.contains("choices")) entry["choices"] = limits["choices"];
            else if (!limits.empty()) entry["range"] = limits;
            if (!p.limits.describe().empty()) entry["allowed"] = p.limits.describe();
            doc.push_back(std::move(entry));
        }
        writeJson(doc, args.require("json"));
        return 0;
    }
    for (const auto& p : list) {
        std::string value = settings.registry().get(p.name);
        std::cout << p.name << " = " << (value.empty() ? "\"\"" : value);
        if (!p.unit.empty() && p.unit != "1") std::cout << " [" << p.unit << "]";
        std::cout << "  (" << p.type << ", default " << (p.defaultValue.empty() ? "\"\"" : p.defaultValue);
        if (std::string allowed = p.limits.describe(); !allowed.empty()) std::cout << "; " << allowed;
        std::cout << ")\n    " << p.description << '\n';
    }
    return 0;
}

}  // namespace heft::app
