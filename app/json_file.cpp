#include "app/json_file.h"

#include "core/error.h"

#include <fstream>
#include <iostream>

namespace heft::app {

void writeJson(const nlohmann::json& doc, const std::string& path) {
    if (path == "-") {
        std::cout << doc.dump(2) << '\n';
        return;
    }
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot write the JSON output");
    out << doc.dump(2) << '\n';
    if (!out) throw Error(path + ": writing the JSON output failed");
}

}  // namespace heft::app
