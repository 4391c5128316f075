#pragma once
// Writes a JSON document to a file (or "-" for standard output); throws heft::Error when the
// file cannot be written.
#include <nlohmann/json.hpp>

#include <string>

namespace heft::app {

void writeJson(const nlohmann::json& doc, const std::string& path);

}  // namespace heft::app
