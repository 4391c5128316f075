#pragma once
// A rigid transform as JSON: its 4x4 matrix, row by row (hand-eye, detections, sim-serve's truth).
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace heft {

inline nlohmann::json transformJson(const Eigen::Isometry3d& T) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
    return rows;
}

}  // namespace heft
