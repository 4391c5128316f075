#pragma once
// What `heft sim-serve` says of itself beside its stream (…/truth.json), for evaluation: where its
// camera truly stands in the arm's base frame and the faults it injects. Another camera says
// nothing.
#include <Eigen/Geometry>

#include <optional>
#include <string>

namespace heft::hw::sim {

struct ServedTruth {
    Eigen::Isometry3d baseFromCamera = Eigen::Isometry3d::Identity();
    double injectedOffset_s = 0;
};

// From a camera spec ("stream:http://HOST:PORT/...") or the truth URL itself; nothing when the
// camera is not a sim-serve one.
std::optional<ServedTruth> servedTruth(const std::string& cameraSpecOrUrl);
// Its injected camera-arm offset (0 when it says nothing).
inline double servedTruthOffset(const std::string& cameraSpecOrUrl) {
    auto t = servedTruth(cameraSpecOrUrl);
    return t ? t->injectedOffset_s : 0.0;
}

}  // namespace heft::hw::sim
