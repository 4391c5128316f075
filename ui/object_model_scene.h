#pragma once
// An object's all-aspect model (core/recog/object_model.h) for the 3D view: its features in the
// held object's own frame (origin at the gripper, metres), coloured by the snapshot they came
// from (hue from the first snapshot to the last: a turning motion's faces in turn).
#include "ui/point_cloud_view.h"

#include <QString>

namespace heft { struct RecognitionParams; }

namespace heft::ui {

// Throws heft::Error when the database cannot be read or holds no such object; `summary` says
// how many points and snapshots the model has and how many were placed by the gripper pose.
// The model is placed with the window's recognition parameters (`params`), as recognition places it.
Scene3D objectModelScene(const QString& databasePath, const QString& object, const RecognitionParams& params, QString& summary);

// What the model's colours mean, for the 3D view's legend (rich text).
QString objectModelLegend(const QString& object);

}  // namespace heft::ui
