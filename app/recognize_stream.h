#pragma once
// heft recognize --source: a live stream recognised continuously, detections served as JSON lines.
#include "app/cli_args.h"
#include "core/db/object_database.h"
#include "core/recog/recognizer.h"
#include "hw/settings.h"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <optional>

namespace heft::app {

int recognizeStream(const Args& args, hw::Settings& settings, const db::ObjectDatabase& database);
// One frame's line of the detection stream (docs/detection-stream.md).
nlohmann::json detectionLine(double time_s, int64_t frame, const Recognition& r, const std::optional<Eigen::Isometry3d>& baseFromCamera);

}  // namespace heft::app
