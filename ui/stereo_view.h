#pragma once
// The live stereo view: left and right images side by side, stereo features on both, a line for
// each correspondence, and the gripper's reported position.
#include "ui/live_frame.h"

#include <QWidget>

namespace heft::ui {

class StereoView : public QWidget {
    Q_OBJECT
public:
    explicit StereoView(QWidget* parent = nullptr);
    void showFrame(LiveFramePtr frame);
    LiveFramePtr frame() const { return frame_; }
    void setShowMatches(bool on);
    // Overlays the operator can toggle.
    enum Overlay { Features = 1, Trails = 2, Snapshots = 4, Gripper = 8, Detections = 16 };
    void setOverlay(Overlay o, bool on);
    bool overlay(Overlay o) const { return overlays_ & o; }
    QSize sizeHint() const override { return {1280, 480}; }

protected:
    void paintEvent(QPaintEvent*) override;

private:
    LiveFramePtr frame_;
    bool showMatches_ = false;  // dense: the operator turns them on
    int overlays_ = Features | Trails | Snapshots | Gripper | Detections;
};

}  // namespace heft::ui
