#pragma once
// The camera and arm panels: what the source is and how it runs (resolution, configured and
// measured frame rate, the calibration loaded, start/stop), and the arm (state, gripper position
// live, the motion and its limits, pause/resume). The emergency stop lives in the toolbar, always
// visible.
#include "ui/live_frame.h"

#include <QElapsedTimer>
#include <QImage>
#include <QWidget>

#include <deque>
#include <memory>
#include <utility>

class QComboBox;
class QGroupBox;
class QHBoxLayout;
class QLabel;
class QLineEdit;
class QDoubleSpinBox;
class QPushButton;
class QTimer;

namespace heft::hw { struct Settings; class Arm; }

namespace heft::ui {

class RigPanel : public QWidget {
    Q_OBJECT
public:
    RigPanel(hw::Settings& settings, QWidget* parent = nullptr);
    ~RigPanel() override;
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

    // The source the next start opens (hw/source_spec.h forms), with the loaded calibration for
    // sources that need one (folder:, uvc:).
    void setSourceSpec(const QString& spec);
    QString sourceSpec() const;
    // Starts recording the running source into dir (empty: a new folder under the recordings
    // location), or stops it.
    void startRecording(const QString& dir = QString());
    void stopRecording();
    bool recording() const { return recording_; }
    // The calibration dialog, collecting views from the newest frame.
    class CalibrationDialog* openCalibrationDialog();

    // A real arm through its driver ("jsonl:HOST:PORT", "ur:HOST"); connects in the background.
    void connectArm(const QString& spec);
    void disconnectArm();
    hw::Arm* driverArm() const { return driverArm_.get(); }
    QString armSpec() const;                // the driver field, as typed
    const QString& calibrationFile() const { return calibrationFile_; }
    // The hand-eye file a live session with this camera and arm uses (heft calibrate-hand-eye).
    QString handEyeFile() const;
    void setHandEyeFile(const QString& path);
    bool runSquareOnArm();  // the path side and speed above, around the arm's current position
    // Stops the real arm now (the window's emergency stop calls this too).
    void emergencyStop();

signals:
    void startRequested();
    void stopRequested();
    void pauseRequested(bool paused);
    void calibrationChanged(QString message);
    void sourceChanged(QString spec, QString calibration);
    void recordingRequested(QString dir);  // empty: stop recording
    void cameraControlsChanged(double exposure, double gain);
    void armMessage(QString message);  // for the log

private:
    QDoubleSpinBox* parameterSpin(const char* name, double step, QWidget* parent);
    QGroupBox* buildCameraBox();
    QHBoxLayout* buildRunButtons(QWidget* camera);
    QHBoxLayout* buildSourceChoice(QWidget* camera);
    void buildRecordButton(QWidget* camera);
    QHBoxLayout* buildCameraControls(QWidget* camera);
    QGroupBox* buildArmBox();
    QGroupBox* buildRealArmBox();
    hw::Settings& settings_;
    QLabel *source_, *resolution_, *rate_, *calibration_, *exposure_;
    QLabel *armState_, *gripper_, *motion_, *limits_, *recordState_, *driverState_;
    QDoubleSpinBox *speed_, *side_, *exposureSpin_, *gainSpin_;
    QPushButton *start_, *stop_, *pause_, *record_, *connectArm_, *runArm_;
    QComboBox* sourceSpec_;
    QLineEdit *driverSpec_, *handEye_;
    QTimer* armTimer_;
    std::shared_ptr<hw::Arm> driverArm_;
    bool connecting_ = false;  // an arm connection under way (off the GUI thread)
    bool recording_ = false;
    QImage lastLeft_, lastRight_;
    void updateDriverState();
    QString calibrationFile_, message_;
    QElapsedTimer clock_;  // runs from the panel's first frame
    // (seconds, frames counted) over the last second: the processed rate during a session (the
    // frames the engine took, not those the camera delivered and the queue dropped), the
    // delivered rate otherwise.
    std::deque<std::pair<double, qint64>> recent_;
    double fps_ = 0;
};

}  // namespace heft::ui
