#pragma once
// What recognition looks at in a stereo frame: each stereo feature's left keypoint, 3D position
// and physical size (feature_size.h). One place, so that `heft recognize`, the test sets and the
// live view all give the recognizer the same (the size check needs the sizes).
#include "core/recog/recognizer.h"
#include "core/stereo_matcher.h"

namespace heft {

SceneFeatures stereoScene(const StereoFeatureSet& set, double focal_px, cv::Size imageSize);

}  // namespace heft
