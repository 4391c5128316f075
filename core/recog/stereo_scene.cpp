#include "core/recog/stereo_scene.h"

#include "core/recog/feature_size.h"

namespace heft {

SceneFeatures stereoScene(const StereoFeatureSet& set, double focal_px, cv::Size imageSize) {
    SceneFeatures scene;
    scene.points.reserve(set.features.size());
    scene.positions_m.reserve(set.features.size());
    scene.sizes_m.reserve(set.features.size());
    for (const auto& f : set.features) {
        scene.points.push_back(f.left.pt);
        scene.positions_m.push_back(f.position_m.cast<float>());
        scene.sizes_m.push_back(physicalSize(f.left.size, float(f.position_m.z()), focal_px));
    }
    scene.descriptors = set.descriptors;
    scene.imageSize = imageSize;
    return scene;
}

SceneFeatures imageScene(const ImageFeatures& features, cv::Size imageSize) {
    SceneFeatures scene;
    scene.points.reserve(features.keypoints.size());
    scene.sizes_px.reserve(features.keypoints.size());
    for (const auto& k : features.keypoints) scene.points.push_back(k.pt), scene.sizes_px.push_back(k.size);
    scene.descriptors = features.descriptors;
    scene.imageSize = imageSize;
    scene.pixelScale = features.pixelScale;
    return scene;
}

}  // namespace heft
