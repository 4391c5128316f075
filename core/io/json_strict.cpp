#include "core/io/json_strict.h"

#include "core/error.h"

#include <iterator>
#include <set>
#include <vector>

namespace heft {

std::optional<nlohmann::json> parseJsonStrict(std::string_view text, const std::string& what) {
    using json = nlohmann::json;
    std::vector<std::set<std::string>> keysOfOpenObjects;
    std::string repeated;
    json::parser_callback_t noteKeys = [&](int, json::parse_event_t event, json& parsed) {
        switch (event) {
        case json::parse_event_t::object_start: keysOfOpenObjects.emplace_back(); break;
        case json::parse_event_t::object_end:
            if (!keysOfOpenObjects.empty()) keysOfOpenObjects.pop_back();
            break;
        case json::parse_event_t::key:
            if (!keysOfOpenObjects.empty() && parsed.is_string() &&
                !keysOfOpenObjects.back().insert(parsed.get<std::string>()).second && repeated.empty())
                repeated = parsed.get<std::string>();
            break;
        default: break;
        }
        return true;
    };
    json doc = json::parse(text.begin(), text.end(), noteKeys, false);
    if (doc.is_discarded()) return std::nullopt;
    if (!repeated.empty()) throw Error(what + ": the key '" + repeated + "' is given twice in one object");
    return doc;
}

std::optional<nlohmann::json> parseJsonStrict(std::istream& in, const std::string& what) {
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parseJsonStrict(text, what);
}

}  // namespace heft
