#include "app/json_file.h"

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/json_text.h"

#include <cstdio>
#include <iostream>

namespace heft::app {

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
