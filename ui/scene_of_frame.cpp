#include "ui/scene_of_frame.h"

#include "ui/label_colours.h"

#include <algorithm>

namespace heft::ui {

Scene3D sceneOf(const LiveFrame& f, const std::vector<QVector3D>& gripperPath) {
    Scene3D scene;
    if (f.session.isEmpty()) {
        // Preview: stereo features, coloured from near (warm) to far (cold).
        for (const auto& feature : f.features) {
            float t = std::clamp((feature.depth_m - 0.4f) / 1.6f, 0.f, 1.f);
            scene.points.push_back({feature.position_m, QColor::fromHsvF(0.66f * t, 0.8f, 1.0f)});
        }
    } else {
        // Teaching: trajectory heads and their recent 3D paths by label, then the snapshot's features.
        for (const auto& t : f.tracks) {
            scene.points.push_back({t.head_m, labelColour(t.label)});
            if (t.trail_m.size() >= 2) scene.lines.push_back({{t.trail_m.begin(), t.trail_m.end()}, labelColour(t.label).darker(130)});
        }
        for (const auto& s : f.snapshot) scene.points.push_back({s.position_m, QColor(255, 255, 255)});
        if (gripperPath.size() >= 2) scene.lines.push_back({gripperPath, QColor(255, 200, 40)});
    }
    // The workspace box (its 12 edges) and the two cameras' frustums, all in the left camera frame.
    if (f.workspaceCorners_m.size() == 8)
        for (int i = 0; i < 8; ++i)
            for (int axis : {1, 2, 4})
                if (!(i & axis)) scene.lines.push_back({{f.workspaceCorners_m[i], f.workspaceCorners_m[i | axis]}, QColor(90, 160, 255)});
    if (f.focal_px > 0 && !f.resolution.isEmpty()) {
        const float depth = 0.12f;
        float hx = float(f.resolution.width()) / 2 / float(f.focal_px) * depth;
        float hy = float(f.resolution.height()) / 2 / float(f.focal_px) * depth;
        for (float cx : {0.f, float(f.baseline_m)}) {
            QVector3D c(cx, 0, 0);
            QVector3D k[4] = {{cx - hx, -hy, depth}, {cx + hx, -hy, depth}, {cx + hx, hy, depth}, {cx - hx, hy, depth}};
            for (int i = 0; i < 4; ++i) {
                scene.lines.push_back({{c, k[i]}, QColor(200, 200, 200)});
                scene.lines.push_back({{k[i], k[(i + 1) % 4]}, QColor(200, 200, 200)});
            }
        }
    }
    // The left camera's axes, 10 cm each: x red (right), y green (down), z blue (forward).
    constexpr float kAxis_m = 0.1f;
    scene.lines.push_back({{QVector3D(0, 0, 0), QVector3D(kAxis_m, 0, 0)}, QColor(230, 60, 60)});
    scene.lines.push_back({{QVector3D(0, 0, 0), QVector3D(0, kAxis_m, 0)}, QColor(60, 200, 80)});
    scene.lines.push_back({{QVector3D(0, 0, 0), QVector3D(0, 0, kAxis_m)}, QColor(70, 120, 255)});
    for (const auto& d : f.detections) {
        // A detection as a box at its position in the 3D view.
        QVector3D h(0.04f, 0.04f, 0.04f);
        scene.boxes.push_back({d.position_m - h, d.position_m + h, QColor(255, 60, 200)});
    }
    return scene;
}

}  // namespace heft::ui
