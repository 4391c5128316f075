#include "hw/sim/served_truth.h"

#include "hw/net/http_get.h"

#include <nlohmann/json.hpp>

namespace heft::hw::sim {

std::optional<ServedTruth> servedTruth(const std::string& spec) {
    std::string url = spec.rfind("stream:", 0) == 0 ? spec.substr(7) : spec;
    const std::string scheme = "http://";
    if (url.rfind(scheme, 0) != 0) return std::nullopt;
    if (url.find("/truth.json") == std::string::npos) url = url.substr(0, url.find('/', scheme.size())) + "/truth.json";
    auto body = net::httpGet(url, 2.0);
    if (!body) return std::nullopt;
    nlohmann::json t = nlohmann::json::parse(*body, nullptr, false);
    if (!t.is_object() || !t.contains("base_from_camera")) return std::nullopt;
    try {
        ServedTruth out;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) out.baseFromCamera.matrix()(r, c) = t["base_from_camera"][size_t(r)][size_t(c)].get<double>();
        out.injectedOffset_s = t.value("injected_offset_s", 0.0);
        return out;
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;
    }
}

}  // namespace heft::hw::sim
