#pragma once
// JSON a user or a peer gives Heft, parsed strictly: nlohmann keeps the last of two equal keys in
// one object without a word, so a truth file or a parameter set with a key given twice would be
// read as something its author did not write. Here that is an error naming the key.
#include <nlohmann/json.hpp>

#include <istream>
#include <optional>
#include <string>
#include <string_view>

namespace heft {

// The document, or nothing when the text is not JSON. Throws heft::Error "WHAT: the key 'K' is
// given twice in one object" for a repeated key (`what` names the file or the session).
std::optional<nlohmann::json> parseJsonStrict(std::string_view text, const std::string& what);
std::optional<nlohmann::json> parseJsonStrict(std::istream& in, const std::string& what);

}  // namespace heft
