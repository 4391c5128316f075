#include "ui/calibration_dialog.h"
#include "ui/user_paths.h"
#include "core/io/image_file.h"

#include "ui/image_convert.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <filesystem>

namespace heft::ui {

namespace {
cv::Mat grey(const cv::Mat& m) {
    if (m.channels() == 1) return m;
    cv::Mat g;
    cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
    return g;
}
}  // namespace

CalibrationDialog::CalibrationDialog(std::function<std::pair<QImage, QImage>()> currentPair, QWidget* parent)
    : QDialog(parent), currentPair_(std::move(currentPair)) {
    setWindowTitle(tr("Stereo calibration"));
    setObjectName("calibrationDialog");
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(makeBoardForm());
    layout->addLayout(makeButtons());
    addViews(layout);
    resize(820, 520);
    refresh();
}

// The chessboard: inner corners and square size.
QFormLayout* CalibrationDialog::makeBoardForm() {
    auto* form = new QFormLayout;
    auto* boardRow = new QHBoxLayout;
    cols_ = new QSpinBox(this), rows_ = new QSpinBox(this);
    cols_->setRange(3, 30), rows_->setRange(3, 30);
    cols_->setValue(9), rows_->setValue(6);
    boardRow->addWidget(cols_);
    boardRow->addWidget(new QLabel("x", this));
    boardRow->addWidget(rows_);
    boardRow->addWidget(new QLabel(tr("inner corners"), this));
    square_ = new QDoubleSpinBox(this);
    square_->setRange(1, 500), square_->setDecimals(1), square_->setValue(25.0), square_->setSuffix(" mm");
    form->addRow(tr("Chessboard"), boardRow);
    form->addRow(tr("Square"), square_);
    return form;
}

// Capture, Add image pairs, Calibrate, Save.
QHBoxLayout* CalibrationDialog::makeButtons() {
    auto* buttons = new QHBoxLayout;
    auto* capture = new QPushButton(tr("Capture view"), this);
    capture->setObjectName("captureView");
    capture->setToolTip(tr("Take the source's current pair; it counts when both images show the whole board"));
    auto* add = new QPushButton(tr("Add image pairs..."), this);
    add->setObjectName("addPairs");
    calibrate_ = new QPushButton(tr("Calibrate"), this);
    calibrate_->setObjectName("calibrate");
    save_ = new QPushButton(tr("Save..."), this);
    save_->setObjectName("saveCalibration");
    for (auto* b : {capture, add, calibrate_, save_}) buttons->addWidget(b);
    connect(capture, &QPushButton::clicked, this, [this] { captureView(); });
    connect(add, &QPushButton::clicked, this, [this] {
        QString f = QFileDialog::getOpenFileName(this, tr("Image list (stereo_calib.xml) or any image of a folder"), userDataDir());
        if (f.isEmpty()) return;
        addPairsFrom(QFileInfo(f).suffix() == "xml" || QFileInfo(f).suffix() == "yml" ? f : QFileInfo(f).absolutePath());
    });
    connect(calibrate_, &QPushButton::clicked, this, [this] { calibrate(); });
    connect(save_, &QPushButton::clicked, this, [this] {
        QString f = QFileDialog::getSaveFileName(this, tr("Save the calibration"), QDir(userDataDir()).filePath("calib.yml"),
                                                 tr("OpenCV YAML (*.yml *.yaml)"));
        if (!f.isEmpty()) saveTo(f);
    });
    return buttons;
}

// The views with their corners and errors, where the board has been, the summary; Close.
void CalibrationDialog::addViews(QVBoxLayout* layout) {
    auto* middle = new QHBoxLayout;
    table_ = new QTableWidget(0, 3, this);
    table_->setObjectName("views");
    table_->setHorizontalHeaderLabels({tr("View"), tr("Corners"), tr("Error (px)")});
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    middle->addWidget(table_, 1);
    coverage_ = new QLabel(this);
    coverage_->setObjectName("coverage");
    coverage_->setMinimumSize(320, 240);
    coverage_->setToolTip(tr("Where the board's corners have been in the left image: cover it all, edges included"));
    middle->addWidget(coverage_);
    layout->addLayout(middle, 1);
    summary_ = new QLabel(tr("Show the board to both cameras at many positions and angles; capture at least 3 views "
                             "(10-20 give a good calibration)."),
                          this);
    summary_->setObjectName("calibrationSummary");
    summary_->setWordWrap(true);
    layout->addWidget(summary_);
    auto* close = new QDialogButtonBox(QDialogButtonBox::Close, this);
    connect(close, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(close);

}

ChessboardSpec CalibrationDialog::board() const {
    ChessboardSpec b;
    b.innerCorners = cv::Size(cols_->value(), rows_->value());
    b.square_m = square_->value() / 1000.0;
    return b;
}

bool CalibrationDialog::addView(const cv::Mat& left, const cv::Mat& right, const QString& name) {
    if (left.empty() || right.empty()) {
        message_ = tr("%1: no image").arg(name);
        refresh();
        return false;
    }
    if (!imageSize_.empty() && left.size() != imageSize_) {
        message_ = tr("%1: %2x%3, the other views are %4x%5").arg(name).arg(left.cols).arg(left.rows)
                       .arg(imageSize_.width).arg(imageSize_.height);
        refresh();
        return false;
    }
    ChessboardView v;
    v.name = name.toStdString();
    if (!detectChessboard(grey(left), board(), v.left) || !detectChessboard(grey(right), board(), v.right)) {
        message_ = tr("%1: the whole %2x%3 board is not visible in both images").arg(name).arg(cols_->value()).arg(rows_->value());
        refresh();
        return false;
    }
    imageSize_ = left.size();
    views_.push_back(std::move(v));
    result_.reset();
    message_ = tr("%1 added (%2 views)").arg(name).arg(views_.size());
    refresh();
    return true;
}

bool CalibrationDialog::captureView() {
    auto [l, r] = currentPair_ ? currentPair_() : std::pair<QImage, QImage>();
    if (l.isNull() || r.isNull()) {
        message_ = tr("no live images: start the source first");
        refresh();
        return false;
    }
    return addView(toBgrMat(l), toBgrMat(r), tr("live view %1").arg(views_.size() + 1));
}

bool CalibrationDialog::addPairsFrom(const QString& listOrFolder) {
    try {
        int added = 0, total = 0;
        for (const auto& [lp, rp] : stereoImagePairs(listOrFolder.toStdString())) {
            ++total;
            cv::Mat l = readImageFile(lp, cv::IMREAD_COLOR), r = readImageFile(rp, cv::IMREAD_COLOR);
            if (l.empty() || r.empty()) {
                message_ = tr("%1: missing or not an image").arg(QString::fromStdString(l.empty() ? lp : rp));
                refresh();
                return false;
            }
            added += addView(l, r, QString::fromStdString(std::filesystem::path(lp).filename().string())) ? 1 : 0;
        }
        message_ = tr("%1 of %2 pairs from %3 show the board").arg(added).arg(total).arg(listOrFolder);
        refresh();
        return added > 0;
    } catch (const std::exception& e) {
        message_ = QString::fromStdString(e.what());
        refresh();
        return false;
    }
}

bool CalibrationDialog::calibrate() {
    try {
        result_ = calibrateStereoViews(views_, imageSize_, board());
        const auto& r = *result_;
        message_ = tr("stereo RMS %1 px over %2 views; left fx %3 fy %4 cx %5 cy %6; right fx %7; baseline %8 m")
                       .arg(r.rms, 0, 'f', 3).arg(r.pairsUsed)
                       .arg(r.left.K.at<double>(0, 0), 0, 'f', 2).arg(r.left.K.at<double>(1, 1), 0, 'f', 2)
                       .arg(r.left.K.at<double>(0, 2), 0, 'f', 2).arg(r.left.K.at<double>(1, 2), 0, 'f', 2)
                       .arg(r.right.K.at<double>(0, 0), 0, 'f', 2).arg(r.baseline_m(), 0, 'f', 4);
        refresh();
        return true;
    } catch (const std::exception& e) {
        result_.reset();
        message_ = QString::fromStdString(e.what());
        refresh();
        return false;
    }
}

bool CalibrationDialog::saveTo(const QString& path) {
    if (!result_) {
        message_ = tr("calibrate first");
        refresh();
        return false;
    }
    try {
        saveStereoCalibration(*result_, path.toStdString());
        QString dir = QFileInfo(path).absolutePath();
        saveRosCameraInfo(*result_, 0, "left", (dir + "/left.yaml").toStdString());
        saveRosCameraInfo(*result_, 1, "right", (dir + "/right.yaml").toStdString());
        message_ = tr("saved %1 (and ROS camera_info left.yaml, right.yaml beside it)").arg(path);
        refresh();
        emit saved(path);
        return true;
    } catch (const std::exception& e) {
        message_ = QString::fromStdString(e.what());
        refresh();
        return false;
    }
}

void CalibrationDialog::refresh() {
    table_->setRowCount(int(views_.size()));
    for (int i = 0; i < int(views_.size()); ++i) {
        table_->setItem(i, 0, new QTableWidgetItem(QString::fromStdString(views_[size_t(i)].name)));
        table_->setItem(i, 1, new QTableWidgetItem(QString::number(views_[size_t(i)].left.size())));
        QString err = result_ && i < int(result_->perViewError_px.size())
                          ? QString::number(result_->perViewError_px[size_t(i)], 'f', 3)
                          : QString("-");
        table_->setItem(i, 2, new QTableWidgetItem(err));
    }
    // Coverage: every view's left corners, one colour per view, over the image's frame.
    QImage cov(320, 240, QImage::Format_RGB32);
    cov.fill(QColor(30, 30, 30));
    if (!imageSize_.empty()) {
        QPainter p(&cov);
        p.setRenderHint(QPainter::Antialiasing);
        double sx = 320.0 / imageSize_.width, sy = 240.0 / imageSize_.height;
        for (size_t i = 0; i < views_.size(); ++i) {
            QColor c = QColor::fromHsv(int(i * 47 % 360), 200, 255);
            p.setPen(Qt::NoPen);
            p.setBrush(c);
            for (const auto& q : views_[i].left) p.drawEllipse(QPointF(q.x * sx, q.y * sy), 2, 2);
        }
    }
    coverage_->setPixmap(QPixmap::fromImage(cov));
    calibrate_->setEnabled(views_.size() >= 3);
    save_->setEnabled(result_.has_value());
    QString head = tr("%1 views").arg(views_.size());
    summary_->setText(message_.isEmpty() ? head : head + " - " + message_);
}

}  // namespace heft::ui
