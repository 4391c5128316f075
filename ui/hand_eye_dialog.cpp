#include "ui/hand_eye_dialog.h"

#include "core/calib/hand_eye_file.h"
#include "hw/arm.h"
#include "hw/session/hand_eye_session.h"
#include "ui/compact_form.h"
#include "ui/image_convert.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace heft::ui {

struct HandEyeDialog::Made {
    hw::LiveHandEye live;
};

namespace {

// "x,y,z" in metres, or nothing for an empty field; false when it is not three numbers.
bool parseCentre(const QString& text, std::optional<Eigen::Vector3d>& out) {
    out.reset();
    if (text.trimmed().isEmpty()) return true;
    const QStringList parts = text.split(',');
    if (parts.size() != 3) return false;
    Eigen::Vector3d c;
    for (int i = 0; i < 3; ++i) {
        bool ok = false;
        c[i] = parts[i].trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(c[i])) return false;
    }
    out = c;
    return true;
}

QTableWidgetItem* cell(const QString& text) {
    auto* item = new QTableWidgetItem(text);
    item->setFlags(item->flags() & ~Qt::ItemIsEditable);
    return item;
}

}  // namespace

HandEyeDialog::HandEyeDialog(const hw::Settings& settings, const HandEyeDialogSetup& setup, QWidget* parent)
    : QDialog(parent), settings_(settings) {
    setWindowTitle(tr("Hand-eye calibration"));
    setObjectName("handEyeDialog");
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(makeForm(setup));
    layout->addLayout(makeButtons());
    addResults(layout);
}

// The arm, the camera and its calibration, the board, the plan of poses, where the file goes.
QFormLayout* HandEyeDialog::makeForm(const HandEyeDialogSetup& setup) {
    QFormLayout* form = compactForm();
    arm_ = new QLineEdit(setup.arm, this), camera_ = new QLineEdit(setup.camera, this);
    calibration_ = new QLineEdit(setup.calibration, this), output_ = new QLineEdit(setup.output, this);
    centre_ = new QLineEdit(this);
    arm_->setObjectName("handEyeArm"), camera_->setObjectName("handEyeCamera"), calibration_->setObjectName("handEyeCalibration");
    centre_->setObjectName("handEyeCentre"), output_->setObjectName("handEyeOutput");
    arm_->setPlaceholderText("jsonl:HOST:PORT or ur:HOST");
    camera_->setPlaceholderText("stream:URL or uvc:DEVICE");
    centre_->setPlaceholderText(tr("x,y,z m (empty: where the gripper stands)"));
    form->addRow(tr("Arm"), arm_);
    form->addRow(tr("Camera"), camera_);
    form->addRow(tr("Calibration"), calibration_);
    auto* boardRow = new QHBoxLayout;
    cols_ = new QSpinBox(this), rows_ = new QSpinBox(this);
    cols_->setRange(3, 30), rows_->setRange(3, 30);
    const ChessboardSpec board;
    cols_->setValue(board.innerCorners.width), rows_->setValue(board.innerCorners.height);
    square_ = new QDoubleSpinBox(this);
    square_->setRange(1, 500), square_->setDecimals(1), square_->setValue(board.square_m * 1000), square_->setSuffix(" mm");
    boardRow->addWidget(cols_), boardRow->addWidget(new QLabel("x", this)), boardRow->addWidget(rows_), boardRow->addWidget(square_);
    form->addRow(tr("Board (inner corners, square)"), boardRow);
    const hw::HandEyePlan plan;
    poses_ = new QSpinBox(this);
    poses_->setObjectName("handEyePoses");
    poses_->setRange(5, 200), poses_->setValue(plan.poses);
    settle_ = new QDoubleSpinBox(this);
    settle_->setObjectName("handEyeSettle");
    settle_->setRange(0, 10), settle_->setDecimals(2), settle_->setValue(plan.settle_s), settle_->setSuffix(" s");
    settle_->setToolTip(tr("After the arm stops, before the frame is taken: at least the camera's latency"));
    auto* planRow = new QHBoxLayout;
    planRow->addWidget(poses_), planRow->addWidget(new QLabel(tr("settle"), this)), planRow->addWidget(settle_);
    form->addRow(tr("Poses"), planRow);
    form->addRow(tr("Centre"), centre_);
    form->addRow(tr("Save as"), output_);
    return form;
}

// Calibrate, Stop, Save.
QHBoxLayout* HandEyeDialog::makeButtons() {
    auto* buttons = new QHBoxLayout;
    start_ = new QPushButton(tr("Calibrate"), this), stop_ = new QPushButton(tr("Stop"), this), save_ = new QPushButton(tr("Save"), this);
    start_->setObjectName("handEyeStart"), stop_->setObjectName("handEyeStop"), save_->setObjectName("handEyeSave");
    start_->setToolTip(tr("Moves the arm through the planned poses: the board in the gripper, facing the camera"));
    stop_->setEnabled(false), save_->setEnabled(false);
    buttons->addWidget(start_), buttons->addWidget(stop_), buttons->addWidget(save_);
    connect(start_, &QPushButton::clicked, this, [this] { start(); });
    connect(stop_, &QPushButton::clicked, this, [this] { stop(); });
    connect(save_, &QPushButton::clicked, this, [this] { saveTo(output_->text()); });

    return buttons;
}

// The progress, the board as the camera sees it, each pose's residuals, the result.
void HandEyeDialog::addResults(QVBoxLayout* layout) {
    progress_ = new QProgressBar(this);
    progress_->setObjectName("handEyeProgress");
    progress_->setFormat(tr("pose %v of %m"));
    progress_->setValue(0);
    status_ = new QLabel(tr("Put the board in the gripper, facing the camera, then Calibrate."), this);
    status_->setObjectName("handEyeStatus");
    status_->setWordWrap(true);
    board_ = new QLabel(this);
    board_->setObjectName("handEyeBoard");
    board_->setMinimumSize(320, 240);
    board_->setAlignment(Qt::AlignCenter);
    table_ = new QTableWidget(0, 5, this);
    table_->setObjectName("handEyeResiduals");
    table_->setHorizontalHeaderLabels({tr("Pose"), tr("Used"), tr("mm"), tr("deg"), tr("right px / why skipped")});
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->verticalHeader()->hide();
    summary_ = new QLabel(this);
    summary_->setObjectName("handEyeSummary");
    summary_->setWordWrap(true);
    layout->addWidget(progress_);
    layout->addWidget(status_);
    auto* results = new QHBoxLayout;
    results->addWidget(board_, 1), results->addWidget(table_, 1);
    layout->addLayout(results, 1);
    layout->addWidget(summary_);
}

HandEyeDialog::~HandEyeDialog() {
    stopRequested_ = true;
    emergencyStop();
    if (worker_.joinable()) worker_.join();
}

void HandEyeDialog::setBusy(bool busy) {
    start_->setEnabled(!busy), stop_->setEnabled(busy);
    for (QWidget* w : std::initializer_list<QWidget*>{arm_, camera_, calibration_, centre_, cols_, rows_, square_, poses_, settle_})
        w->setEnabled(!busy);
}

void HandEyeDialog::fail(const QString& why) {
    message_ = why;
    status_->setText(why);
}

bool HandEyeDialog::start() {
    if (running_) return fail(tr("a calibration is running")), false;
    if (arm_->text().trimmed().isEmpty()) return fail(tr("Arm: name the arm's driver (jsonl:HOST:PORT or ur:HOST)")), false;
    if (camera_->text().trimmed().isEmpty()) return fail(tr("Camera: name the live camera (stream:URL or uvc:DEVICE)")), false;
    if (calibration_->text().trimmed().isEmpty())
        return fail(tr("Calibration: the camera's stereo calibration file (Calibrate... in the camera panel makes one)")), false;
    std::optional<Eigen::Vector3d> centre;
    if (!parseCentre(centre_->text(), centre))
        return fail(tr("Centre: '%1' is not x,y,z in metres").arg(centre_->text())), false;
    hw::HandEyePlan plan;
    plan.poses = poses_->value(), plan.settle_s = settle_->value();
    ChessboardSpec board;
    board.innerCorners = cv::Size(cols_->value(), rows_->value()), board.square_m = square_->value() / 1000;
    hw::SourceOptions camera;
    camera.calib = calibration_->text().toStdString();
    const std::string armSpec = arm_->text().trimmed().toStdString(), cameraSpec = camera_->text().trimmed().toStdString();
    if (worker_.joinable()) worker_.join();
    result_.reset(), made_.reset();
    table_->setRowCount(0), summary_->clear(), save_->setEnabled(false);
    progress_->setRange(0, plan.poses), progress_->setValue(0);
    status_->setText(tr("connecting to %1 and %2 ...").arg(arm_->text(), camera_->text()));
    stopRequested_ = false, running_ = true;
    setBusy(true);
    worker_ = std::thread([this, plan, board, camera, armSpec, cameraSpec, centre] {
        hw::HandEyeHooks hooks;
        hooks.stopRequested = [this] { return stopRequested_.load(); };
        hooks.armReady = [this](hw::Arm* arm) {
            std::lock_guard lock(armMutex_);
            arm_held_ = arm;
        };
        hooks.progress = [this](const std::string& line) {
            QMetaObject::invokeMethod(this, [this, l = QString::fromStdString(line)] { status_->setText(l); }, Qt::QueuedConnection);
        };
        hooks.onSample = [this](int pose, const HandEyeSample& s) {
            cv::Mat left = s.left.clone();
            QMetaObject::invokeMethod(this, [this, pose, left] { showSample(pose, left); }, Qt::QueuedConnection);
        };
        auto made = std::make_shared<Made>();
        QString error;
        try {
            made->live = hw::calibrateHandEyeAt(armSpec, cameraSpec, camera, settings_, plan, centre, board, HandEyeLimits{}, hooks);
        } catch (const std::exception& e) {
            error = QString::fromStdString(e.what());
        }
        QMetaObject::invokeMethod(this, [this, made, error] {
            running_ = false;
            setBusy(false);
            if (!error.isEmpty()) {
                fail(error);
                emit finished(false);
                return;
            }
            made_ = made, result_ = made->live.result;
            showResult();
            emit finished(result_->refused.empty());
        }, Qt::QueuedConnection);
    });
    return true;
}

void HandEyeDialog::stop() {
    stopRequested_ = true;
    emergencyStop();
    status_->setText(tr("stopping: the arm is stopped"));
}

void HandEyeDialog::emergencyStop() {
    std::lock_guard lock(armMutex_);
    if (arm_held_) arm_held_->stop();
}

// The board as the pose saw it: its corners drawn where OpenCV finds them (none: not seen).
void HandEyeDialog::showSample(int pose, const cv::Mat& left) {
    progress_->setValue(std::min(progress_->maximum(), pose + 1));
    cv::Mat shown;
    if (left.channels() == 1) cv::cvtColor(left, shown, cv::COLOR_GRAY2BGR);
    else shown = left.clone();
    cv::Mat grey;
    cv::cvtColor(shown, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corners;
    const cv::Size size(cols_->value(), rows_->value());
    const bool seen = cv::findChessboardCorners(grey, size, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    cv::drawChessboardCorners(shown, size, corners, seen);
    board_->setPixmap(QPixmap::fromImage(toQImage(shown)).scaled(board_->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
    board_->setToolTip(seen ? tr("pose %1: the board seen").arg(pose + 1) : tr("pose %1: no board found in the left image").arg(pose + 1));
}

void HandEyeDialog::showResult() {
    const HandEyeResult& r = *result_;
    table_->setRowCount(int(r.poses.size()));
    for (int i = 0; i < int(r.poses.size()); ++i) {
        const PoseResidual& p = r.poses[size_t(i)];
        table_->setItem(i, 0, cell(QString::fromStdString(p.name)));
        table_->setItem(i, 1, cell(p.used ? tr("yes") : tr("no")));
        table_->setItem(i, 2, cell(p.used ? QString::number(p.position_mm, 'f', 2) : QString()));
        table_->setItem(i, 3, cell(p.used ? QString::number(p.rotation_deg, 'f', 3) : QString()));
        table_->setItem(i, 4, cell(p.used ? QString::number(p.rightError_px, 'f', 2) : QString::fromStdString(p.skipped)));
    }
    const Eigen::Vector3d c = r.baseFromCamera.translation();
    QString text = tr("%1: the camera at (%2, %3, %4) m in the arm's base frame; %5 poses used, %6 skipped; median residual %7 mm, %8 deg")
                       .arg(QString::fromStdString(r.method))
                       .arg(c.x(), 0, 'f', 4).arg(c.y(), 0, 'f', 4).arg(c.z(), 0, 'f', 4)
                       .arg(r.posesUsed).arg(r.posesSkipped)
                       .arg(r.residual_mm, 0, 'f', 2).arg(r.residual_deg, 0, 'f', 3);
    if (!r.refused.empty()) text += tr("\nRefused, nothing to save: %1").arg(QString::fromStdString(r.refused));
    summary_->setText(text);
    status_->setText(r.refused.empty() ? tr("Calibrated: Save writes the file a live session takes (--hand-eye)") : tr("Refused"));
    save_->setEnabled(r.refused.empty());
}

QString HandEyeDialog::summary() const { return summary_->text(); }

bool HandEyeDialog::saveTo(const QString& path) {
    if (!made_ || !result_ || !result_->refused.empty()) return fail(tr("nothing to save: calibrate first")), false;
    if (path.trimmed().isEmpty()) return fail(tr("Save as: name the hand-eye file")), false;
    try {
        const hw::LiveHandEye& l = made_->live;
        saveHandEye(handEyeFileFor(l.result, l.calibration, l.arm, l.camera), path.toStdString());
    } catch (const std::exception& e) {
        return fail(QString::fromStdString(e.what())), false;
    }
    output_->setText(path);
    status_->setText(tr("saved %1").arg(path));
    emit saved(path);
    return true;
}

}  // namespace heft::ui
