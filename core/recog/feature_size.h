#pragma once
// The physical size of a stereo feature: its keypoint's diameter (px) times its depth over the
// focal length, in metres. A point of an object keeps its size however far the object is, so a
// scene feature and the database feature it matches must agree in size (Lowe 2004, 7.3, checks
// each match's scale against the object's; stereo gives it per match, with no pose needed).
#include "core/db/object_database.h"

#include <vector>

namespace heft {

// size_px * z_m / focal_px; 0 when any is unknown (not positive or not finite).
float physicalSize(float size_px, float z_m, double focal_px);

// Per row of `set` (before its positions move, e.g. by recog.object_frame): the physical size,
// 0 where unknown. The focal length of each snapshot is read off its own features: positions
// were triangulated from the left keypoints, so x_px = fx * X / Z + cx holds exactly.
std::vector<float> physicalSizes(const db::ObjectFeatureSet& set);

}  // namespace heft
