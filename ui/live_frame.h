#pragma once
// What the engine thread hands the GUI for one frame: immutable once published.
#include <QImage>
#include <QMetaType>
#include <QPointF>
#include <QVector>
#include <QVector3D>

#include <memory>

namespace heft::ui {

struct LiveFeature {
    QPointF left, right;
    float depth_m = 0;
    QVector3D position_m;  // left camera frame
};

struct LiveFrame {
    qint64 index = 0;
    double time_s = 0;
    QImage left, right;
    QVector<LiveFeature> features;
    int leftSift = 0, rightSift = 0;
    double siftMs = 0, matchMs = 0;
    QPointF gripperImage;  // the reported gripper position projected into the left image
};

using LiveFramePtr = std::shared_ptr<const LiveFrame>;

}  // namespace heft::ui

Q_DECLARE_METATYPE(heft::ui::LiveFramePtr)
