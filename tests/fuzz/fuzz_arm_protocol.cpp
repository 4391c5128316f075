// The arm protocol both ways, one line at a time: what the arm server reads from a client and
// what the driver reads from an arm. Neither parser may throw at all; answers must be valid JSON.
#include "hw/arm_drivers/jsonl_arm_protocol.h"
#include "fuzz_target.h"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string_view all(reinterpret_cast<const char*>(data), size);
    for (size_t start = 0; start <= all.size();) {
        size_t end = all.find('\n', start);
        if (end == std::string_view::npos) end = all.size();
        std::string line(all.substr(start, end - start));
        start = end + 1;
        auto request = heft::hw::parseArmRequest(line, 0.25);
        if (request.kind == heft::hw::ArmRequest::Kind::Bad && request.error.empty()) std::abort();
        std::string answer = heft::hw::armAnswer(false, request.error, request.idJson);
        if (nlohmann::json::parse(answer, nullptr, false).is_discarded()) std::abort();
        auto report = heft::hw::parseArmReport(line);
        if (report.kind == heft::hw::ArmReport::Kind::State &&
            (!report.state.position_m.allFinite() || std::abs(report.state.orientation.norm() - 1) > 1e-6))
            std::abort();
    }
    return 0;
}
