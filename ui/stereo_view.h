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
    QSize sizeHint() const override { return {1280, 480}; }

protected:
    void paintEvent(QPaintEvent*) override;

private:
    LiveFramePtr frame_;
    bool showMatches_ = true;
};

}  // namespace heft::ui
