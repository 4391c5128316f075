#pragma once
// The messages of Heft's JSON-lines arm protocol (docs/arm-protocol.md), parsed in one place for
// both ends: the arm server reads requests, the driver reads reports. Neither parser throws:
// anything malformed comes back as Bad with a reason, so no line a peer sends can end a process.
#include "hw/arm.h"

#include <optional>
#include <string>

namespace heft::hw {

constexpr const char* kArmProtocol = "heft-arm/1";

struct ArmRequest {
    enum class Kind { Hello, Heartbeat, Stop, Move, Bad } kind = Kind::Bad;
    std::string protocol;        // Hello
    MotionCommand motion;        // Move
    std::optional<std::string> idJson;  // the request's "id", as JSON text, echoed in the answer
    std::string error;           // Bad: what is wrong, for the {"ok":false} answer
};
// `defaultAcceleration` fills a move without acceleration_mps2.
ArmRequest parseArmRequest(const std::string& line, double defaultAcceleration_mps2);

struct ArmReport {
    enum class Kind { State, Accepted, Refused, Other, Bad } kind = Kind::Bad;
    ArmState state;              // State: finite position within kArmMaxReach_m, unit orientation
    std::string arm;             // Accepted hello: the arm's name
    std::string role;            // Accepted hello: "control" or "observe" ("control" when absent)
    std::string error;           // Refused: the arm's reason; Bad: what is wrong
};
ArmReport parseArmReport(const std::string& line);

// Answers and reports as lines (without '\n').
std::string armAnswer(bool ok, const std::string& error, const std::optional<std::string>& idJson = {});
std::string armHelloAnswer(const std::string& arm, const std::string& role);
std::string armStateReport(double t_s, const ArmState& s, bool moving);

}  // namespace heft::hw
