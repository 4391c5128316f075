#pragma once
// The camera and arm panels: what the source is and how it runs (resolution, configured and
// measured frame rate, the calibration loaded, start/stop), and the arm (state, gripper position
// live, the motion and its limits, pause/resume). The emergency stop lives in the toolbar, always
// visible.
#include "ui/live_frame.h"

#include <QElapsedTimer>
#include <QWidget>

class QLabel;
class QDoubleSpinBox;
class QPushButton;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class RigPanel : public QWidget {
    Q_OBJECT
public:
    RigPanel(hw::Settings& settings, QWidget* parent = nullptr);
    void showFrame(const LiveFrame& frame);
    double measuredFps() const { return fps_; }
    QLabel* gripperLabel() const { return gripper_; }
    QLabel* calibrationLabel() const { return calibration_; }
    // Loads a stereo calibration (OpenCV YAML/XML) for the simulated rig to use from its next
    // start: its rectified focal length, baseline and image size. False, with the reason in
    // message(), when the file does not load; the rig then keeps its calibration.
    bool loadCalibration(const QString& path);
    const QString& message() const { return message_; }
    void setRunning(bool running, bool paused);

signals:
    void startRequested();
    void stopRequested();
    void pauseRequested(bool paused);
    void calibrationChanged(QString message);

private:
    hw::Settings& settings_;
    QLabel *source_, *resolution_, *rate_, *calibration_, *exposure_;
    QLabel *armState_, *gripper_, *motion_, *limits_;
    QDoubleSpinBox *speed_, *side_;
    QPushButton *start_, *stop_, *pause_;
    QString calibrationFile_, message_;
    QElapsedTimer clock_;
    qint64 lastFrame_ = -1;
    double fps_ = 0;
};

}  // namespace heft::ui
