#pragma once
// A JSON document as text. Bytes that are not UTF-8 (a path from another system) become U+FFFD
// instead of nlohmann's exception after the work is done: one rule for every JSON Heft writes.
#include <nlohmann/json.hpp>

#include <string>

namespace heft {

// indent -1: one line.
inline std::string jsonText(const nlohmann::json& doc, int indent = -1) {
    return doc.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace heft
