#pragma once
// Writes a JSON document to a file (or "-" for standard output) with core/io/atomic_file.h: the
// old file stays whole on any write error, which throws heft::Error naming the path.
#include "core/io/json_text.h"

#include <nlohmann/json.hpp>

#include <string>

namespace heft::app {

void writeJson(const nlohmann::json& doc, const std::string& path);
using heft::jsonText;  // core/io/json_text.h

}  // namespace heft::app
