#pragma once
// What the 3D view shows for one frame, in the left camera frame: stereo features by depth in the
// preview; trajectory heads and their recent 3D paths by label, the snapshot's features and the
// gripper's path while teaching; the workspace box, both cameras' frustums and the detections.
// Point i of the result is feature i (preview) or trajectory i, then snapshot feature i - tracks.
#include "ui/live_frame.h"
#include "ui/point_cloud_view.h"

#include <vector>

namespace heft::ui {

Scene3D sceneOf(const LiveFrame& frame, const std::vector<QVector3D>& gripperPath);

}  // namespace heft::ui
