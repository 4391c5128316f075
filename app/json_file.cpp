#include "app/json_file.h"

#include "core/error.h"
#include "core/io/atomic_file.h"

#include <cstdio>
#include <iostream>

namespace heft::app {

std::string jsonText(const nlohmann::json& doc, int indent) {
    // Text that is not UTF-8 (a path from another system) is replaced, not a failure after the work.
    return doc.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void writeJson(const nlohmann::json& doc, const std::string& path) {
    std::string text = jsonText(doc, 2) + "\n";
    if (path == "-") {
        std::cout << text << std::flush;
        if (!std::cout) throw Error("writing the JSON output to standard output failed");
        return;
    }
    writeFileAtomically(path, text);
}

}  // namespace heft::app
