#pragma once
// heft recognize --source: a live stream recognised continuously, detections served as JSON lines.
#include "app/cli_args.h"
#include "core/db/object_database.h"
#include "core/recog/recognizer.h"
#include "hw/settings.h"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <functional>
#include <optional>

namespace heft::app {

int recognizeStream(const Args& args, hw::Settings& settings, const db::ObjectDatabase& database);
// One frame's line of the detection stream (docs/detection-stream.md).
// `inObjectFrame(d)`: the detection's view is placed in its object's own frame (recog.object_frame:
// the gripper's frame when it was taught), so its pose is the object's.
nlohmann::json detectionLine(double time_s, int64_t frame, const Recognition& r, const std::optional<Eigen::Isometry3d>& baseFromCamera,
                             const std::function<bool(const Detection&)>& inObjectFrame);

}  // namespace heft::app
