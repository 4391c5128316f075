#pragma once
// What recognition looks at in a stereo frame: each stereo feature's left keypoint, 3D position
// and physical size (feature_size.h); in a single image: its keypoints, their sizes and the
// working resolution SIFT ran at. One place, so that `heft recognize`, `heft recognize-eval`, the
// test sets and the live view all give the recognizer the same (the size checks need the sizes).
#include "core/recog/recognizer.h"
#include "core/sift_features.h"
#include "core/stereo_matcher.h"

namespace heft {

SceneFeatures stereoScene(const StereoFeatureSet& set, double focal_px, cv::Size imageSize);
SceneFeatures imageScene(const ImageFeatures& features, cv::Size imageSize);

}  // namespace heft
