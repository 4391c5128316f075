#pragma once
// Tools > Hand-eye calibration: where the camera stands in the arm's base frame, measured with a
// board the gripper holds (the same procedure as `heft calibrate-hand-eye`,
// hw/session/hand_eye_session.h). The operator names the arm, the camera and its calibration
// (filled in from the camera and arm panels), Heft plans and drives the poses on a thread of its
// own; the dialog shows the poses' progress, the board each pose saw, every pose's residual and
// the result, and saves the file a live session takes (--hand-eye).
#include "core/calib/hand_eye.h"

#include <QDialog>

#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QDoubleSpinBox;
class QTableWidget;

class QFormLayout;
class QHBoxLayout;
class QVBoxLayout;

namespace heft::hw { struct Settings; class Arm; }

namespace heft::ui {

struct HandEyeDialogSetup {
    QString arm, camera, calibration;  // the panels' driver, source and calibration file
    QString output;                    // where Save suggests to write
};

class HandEyeDialog : public QDialog {
    Q_OBJECT
public:
    HandEyeDialog(const hw::Settings& settings, const HandEyeDialogSetup& setup, QWidget* parent = nullptr);
    ~HandEyeDialog() override;  // stops a calibration under way (the arm first) and waits for it

    // Starts the calibration in the background; false, with the reason in message(), when a field
    // is malformed or one is already running.
    bool start();
    void stop();           // the arm stopped, the calibration abandoned
    void emergencyStop();  // the arm stopped now, from any thread
    bool running() const { return running_; }
    // After a finished calibration within the limits: writes the file (false, with the reason).
    bool saveTo(const QString& path);
    const std::optional<HandEyeResult>& result() const { return result_; }
    const QString& message() const { return message_; }
    QString summary() const;  // the result as the dialog shows it (empty before one)

signals:
    void finished(bool ok);   // the calibration ended (ok: a result within the limits)
    void saved(QString path); // the hand-eye file written

private:
    QFormLayout* makeForm(const HandEyeDialogSetup& setup);
    QHBoxLayout* makeButtons();
    void addResults(QVBoxLayout* layout);
    void showSample(int pose, const cv::Mat& left);
    void showResult();
    void fail(const QString& why);
    void setBusy(bool busy);

    const hw::Settings& settings_;
    QLineEdit *arm_, *camera_, *calibration_, *centre_, *output_;
    QSpinBox *cols_, *rows_, *poses_;
    QDoubleSpinBox *square_, *settle_;
    QProgressBar* progress_;
    QLabel *board_, *status_, *summary_;
    QTableWidget* table_;
    QPushButton *start_, *stop_, *save_;

    std::thread worker_;
    std::atomic<bool> stopRequested_{false}, running_{false};
    std::mutex armMutex_;
    hw::Arm* arm_held_ = nullptr;  // the worker's arm while it holds one
    std::optional<HandEyeResult> result_;
    // What the file records with the result: the rectified camera and the names.
    struct Made;
    std::shared_ptr<Made> made_;
    QString message_;
};

}  // namespace heft::ui
