#pragma once
// The camera panel's stereo calibration dialog: collects chessboard views live from the running
// source (or from image pairs on disk), shows where the board has been (coverage of the left
// image) and each view's error, calibrates with OpenCV (core/calib) and saves the file every
// --calib reads, with ROS camera_info files beside it.
#include "core/calib/stereo_calibrator.h"

#include <QDialog>
#include <QImage>

#include <functional>
#include <optional>
#include <utility>

class QLabel;
class QSpinBox;
class QDoubleSpinBox;
class QTableWidget;
class QPushButton;

class QFormLayout;
class QHBoxLayout;
class QVBoxLayout;

namespace heft::ui {

class CalibrationDialog : public QDialog {
    Q_OBJECT
public:
    // currentPair: the source's newest left/right images (null images when none is running).
    CalibrationDialog(std::function<std::pair<QImage, QImage>()> currentPair, QWidget* parent = nullptr);

    // Each returns false with the reason in message().
    bool captureView();                         // the current pair, when both images show the board
    bool addPairsFrom(const QString& listOrFolder);  // an OpenCV image list or a folder of leftNN/rightNN
    bool calibrate();
    bool saveTo(const QString& path);           // and left.yaml/right.yaml (ROS camera_info) beside it
    int viewCount() const { return int(views_.size()); }
    const std::optional<StereoCalibrationResult>& result() const { return result_; }
    const QString& message() const { return message_; }

signals:
    void saved(QString path);

private:
    QFormLayout* makeBoardForm();
    QHBoxLayout* makeButtons();
    void addViews(QVBoxLayout* layout);
    bool addView(const cv::Mat& left, const cv::Mat& right, const QString& name);
    ChessboardSpec board() const;
    void refresh();
    std::function<std::pair<QImage, QImage>()> currentPair_;
    std::vector<ChessboardView> views_;
    cv::Size imageSize_;
    std::optional<StereoCalibrationResult> result_;
    QString message_;
    QSpinBox *cols_, *rows_;
    QDoubleSpinBox* square_;
    QTableWidget* table_;
    QLabel *coverage_, *summary_;
    QPushButton *calibrate_, *save_;
};

}  // namespace heft::ui
