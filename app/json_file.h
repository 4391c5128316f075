#pragma once
// Writes a JSON document to a file (or "-" for standard output) with core/io/atomic_file.h: the
// old file stays whole on any write error, which throws heft::Error naming the path.
#include <nlohmann/json.hpp>

#include <string>

namespace heft::app {

void writeJson(const nlohmann::json& doc, const std::string& path);
// The document as text (indent -1: one line); bytes that are not UTF-8 become U+FFFD.
std::string jsonText(const nlohmann::json& doc, int indent);

}  // namespace heft::app
