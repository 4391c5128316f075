#pragma once
// The camera and arm panels: what the source is and how it runs (resolution, configured and
// measured frame rate, calibration), and the arm (state, gripper position live, the motion and
// its limits). The emergency stop lives in the toolbar, always visible.
#include "ui/live_frame.h"

#include <QElapsedTimer>
#include <QWidget>

class QLabel;
class QDoubleSpinBox;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class RigPanel : public QWidget {
    Q_OBJECT
public:
    RigPanel(hw::Settings& settings, QWidget* parent = nullptr);
    void showFrame(const LiveFrame& frame);
    double measuredFps() const { return fps_; }
    QLabel* gripperLabel() const { return gripper_; }

private:
    hw::Settings& settings_;
    QLabel *source_, *resolution_, *rate_, *calibration_;
    QLabel *armState_, *gripper_, *limits_;
    QDoubleSpinBox* speed_;
    QElapsedTimer clock_;
    qint64 lastFrame_ = -1;
    double fps_ = 0;
};

}  // namespace heft::ui
