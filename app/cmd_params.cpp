#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"

#include <iostream>

namespace heft::app {

int runParams(int argc, char** argv) {
    Args args(argc, argv, 1, {"json"}, {});
    hw::Settings settings;
    applySettings(settings, args);
    const auto& list = settings.registry().list();
    if (args.has("json")) {
        nlohmann::json doc = nlohmann::json::array();
        for (const auto& p : list)
            doc.push_back({{"name", p.name}, {"type", p.type}, {"default", p.defaultValue}, {"unit", p.unit},
                           {"value", settings.registry().get(p.name)}, {"description", p.description}});
        writeJson(doc, args.require("json"));
        return 0;
    }
    for (const auto& p : list) {
        std::string value = settings.registry().get(p.name);
        std::cout << p.name << " = " << (value.empty() ? "\"\"" : value);
        if (!p.unit.empty() && p.unit != "1") std::cout << " [" << p.unit << "]";
        std::cout << "  (" << p.type << ", default " << (p.defaultValue.empty() ? "\"\"" : p.defaultValue) << ")\n    "
                  << p.description << '\n';
    }
    return 0;
}

}  // namespace heft::app
