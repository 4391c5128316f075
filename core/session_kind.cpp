#include "core/session_kind.h"

#include "core/error.h"

namespace heft {

const char* sessionKindName(SessionKind k) {
    switch (k) {
    case SessionKind::ArmTraining: return "arm_training";
    case SessionKind::ObjectTeaching: return "object_teaching";
    case SessionKind::Image: return "image";
    case SessionKind::Manual: return "manual";
    case SessionKind::Test: return "test";
    }
    return "?";
}

SessionKind sessionKindFromName(const std::string& n) {
    for (auto k : {SessionKind::ArmTraining, SessionKind::ObjectTeaching, SessionKind::Image, SessionKind::Manual,
                   SessionKind::Test})
        if (n == sessionKindName(k)) return k;
    throw Error("unknown session kind '" + n + "'");
}

}  // namespace heft
