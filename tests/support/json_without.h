#pragma once
// A JSON document without the keys that differ between two runs that should agree (times,
// timings, paths), at every depth: what is left is compared whole.
#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>

namespace heft::test {

inline nlohmann::json withoutKeys(nlohmann::json j, std::initializer_list<const char*> keys) {
    if (j.is_object()) {
        for (const char* k : keys) j.erase(k);
        for (auto& [key, value] : j.items()) value = withoutKeys(value, keys);
    } else if (j.is_array()) {
        for (auto& v : j) v = withoutKeys(v, keys);
    }
    return j;
}

}  // namespace heft::test
