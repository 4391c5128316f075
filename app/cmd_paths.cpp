// `heft paths`: where this Heft finds its resources and keeps the user's files.
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/error.h"
#include "hw/resources.h"
#include "ui/user_paths.h"

#include <iostream>

namespace heft::app {

int runPaths(int argc, char** argv) {
    Args args = argsFor("paths", argc, argv);
    ui::setApplicationIdentity();
    std::string scene;
    try {
        scene = hw::resourcePath("scenes/default.yml");
    } catch (const Error& e) {
        scene = std::string("(not found: ") + e.what() + ")";
    }
    nlohmann::json doc = {{"resource_roots", hw::resourceRoots()},
                          {"default_scene", scene},
                          {"data", ui::userDataDir().toStdString()},
                          {"databases", ui::userDatabasesDir().toStdString()},
                          {"recordings", ui::userRecordingsDir().toStdString()},
                          {"settings", ui::userSettingsFile().toStdString()}};
    if (args.has("json")) {
        writeJson(doc, args.require("json"));
        return 0;
    }
    std::cout << "resources (searched in order):\n";
    for (const auto& r : hw::resourceRoots()) std::cout << "  " << r << '\n';
    std::cout << "default scene:  " << scene << '\n'
              << "databases:      " << doc["databases"].get<std::string>() << '\n'
              << "recordings:     " << doc["recordings"].get<std::string>() << '\n'
              << "settings:       " << doc["settings"].get<std::string>() << '\n';
    return 0;
}

}  // namespace heft::app
