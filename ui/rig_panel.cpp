#include "ui/rig_panel.h"

#include "core/calibration.h"
#include "hw/settings.h"

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace heft::ui {

RigPanel::RigPanel(hw::Settings& settings, QWidget* parent) : QWidget(parent), settings_(settings) {
    auto* layout = new QVBoxLayout(this);
    auto* camera = new QGroupBox(tr("Camera"), this);
    auto* cf = new QFormLayout(camera);
    source_ = new QLabel(tr("simulated stereo rig (not started)"), camera);
    source_->setWordWrap(true);
    resolution_ = new QLabel(QString("%1 x %2").arg(settings_.sim.width).arg(settings_.sim.height), camera);
    rate_ = new QLabel("-", camera);
    calibration_ = new QLabel(tr("the simulated rig's own: focal %1 px, baseline %2 m, rectified")
                                  .arg(settings_.sim.focal_px, 0, 'f', 1).arg(settings_.sim.baseline_m, 0, 'f', 3), camera);
    calibration_->setWordWrap(true);
    exposure_ = new QLabel(tr("not adjustable on this source (the simulator's sensor model is in Settings, sim.*)"), camera);
    exposure_->setWordWrap(true);
    auto* loadCalib = new QPushButton(tr("Load calibration..."), camera);
    loadCalib->setObjectName("loadCalibration");
    connect(loadCalib, &QPushButton::clicked, this, [this] {
        QString f = QFileDialog::getOpenFileName(this, tr("Stereo calibration"), calibrationFile_,
                                                 tr("OpenCV calibration (*.yml *.yaml *.xml);;All files (*)"));
        if (!f.isEmpty()) loadCalibration(f);
    });
    auto* runRow = new QHBoxLayout;
    start_ = new QPushButton(tr("Start"), camera);
    stop_ = new QPushButton(tr("Stop"), camera);
    runRow->addWidget(start_);
    runRow->addWidget(stop_);
    connect(start_, &QPushButton::clicked, this, &RigPanel::startRequested);
    connect(stop_, &QPushButton::clicked, this, &RigPanel::stopRequested);
    cf->addRow(tr("Source"), source_);
    cf->addRow(tr("Resolution"), resolution_);
    cf->addRow(tr("Frame rate"), rate_);
    cf->addRow(tr("Calibration"), calibration_);
    cf->addRow(QString(), loadCalib);
    cf->addRow(tr("Exposure, gain"), exposure_);
    cf->addRow(QString(), runRow);
    layout->addWidget(camera);

    auto* arm = new QGroupBox(tr("Arm"), this);
    auto* af = new QFormLayout(arm);
    armState_ = new QLabel(tr("simulated arm: connected, idle"), arm);
    gripper_ = new QLabel("-", arm);
    motion_ = new QLabel(tr("square path in the plane facing the cameras"), arm);
    motion_->setWordWrap(true);
    limits_ = new QLabel("-", arm);
    limits_->setWordWrap(true);
    speed_ = new QDoubleSpinBox(arm);
    speed_->setRange(0.01, 0.5);
    speed_->setSingleStep(0.01);
    speed_->setDecimals(2);
    speed_->setSuffix(" m/s");
    speed_->setValue(settings_.sim.arm_speed_mps);
    // The speed of the next session's square path (the workspace's speed limit still applies).
    connect(speed_, &QDoubleSpinBox::valueChanged, this, [this](double v) { settings_.sim.arm_speed_mps = v; });
    side_ = new QDoubleSpinBox(arm);
    side_->setObjectName("pathSide");
    side_->setRange(0, 1.0);
    side_->setSingleStep(0.05);
    side_->setDecimals(2);
    side_->setSuffix(" m");
    side_->setSpecialValueText(tr("the scene's"));
    side_->setValue(settings_.sim.path_side_m);
    side_->setToolTip(tr("Side of the square path of the next session; the arm refuses a path that leaves its workspace. "
                         "Train the arm and teach with the same path."));
    connect(side_, &QDoubleSpinBox::valueChanged, this, [this](double v) { settings_.sim.path_side_m = v; });
    pause_ = new QPushButton(tr("Pause"), arm);
    pause_->setObjectName("pauseArm");
    pause_->setCheckable(true);
    pause_->setToolTip(tr("Hold the session and the arm where they are; press again to go on"));
    connect(pause_, &QPushButton::toggled, this, [this](bool on) {
        pause_->setText(on ? tr("Resume") : tr("Pause"));
        emit pauseRequested(on);
    });
    af->addRow(tr("State"), armState_);
    af->addRow(tr("Gripper"), gripper_);
    af->addRow(tr("Motion"), motion_);
    af->addRow(tr("Path side"), side_);
    af->addRow(tr("Speed"), speed_);
    af->addRow(tr("Limits"), limits_);
    af->addRow(QString(), pause_);
    layout->addWidget(arm);
    layout->addStretch(1);
    setRunning(false, false);
    clock_.start();
}

void RigPanel::setRunning(bool running, bool paused) {
    start_->setEnabled(!running);
    stop_->setEnabled(running);
    pause_->setEnabled(running);
    if (!running && pause_->isChecked()) {
        QSignalBlocker block(pause_);
        pause_->setChecked(false);
        pause_->setText(tr("Pause"));
    }
    if (running && paused) armState_->setText(tr("simulated arm: paused (holding)"));
}

bool RigPanel::loadCalibration(const QString& path) {
    try {
        StereoCalibration c = StereoCalibration::load(path.toStdString());
        settings_.sim.focal_px = c.fx();
        settings_.sim.baseline_m = c.baseline_m();
        settings_.sim.width = c.imageSize().width;
        settings_.sim.height = c.imageSize().height;
        calibrationFile_ = path;
        calibration_->setText(tr("%1: %2 x %3, focal %4 px, baseline %5 m, %6; the simulated rig uses it from its next start")
                                  .arg(QFileInfo(path).fileName()).arg(c.imageSize().width).arg(c.imageSize().height)
                                  .arg(c.fx(), 0, 'f', 1).arg(c.baseline_m(), 0, 'f', 4)
                                  .arg(c.needsRemap() ? tr("raw images, rectified on load") : tr("rectified")));
        resolution_->setText(QString("%1 x %2").arg(c.imageSize().width).arg(c.imageSize().height));
        message_ = tr("calibration loaded from %1").arg(path);
        emit calibrationChanged(message_);
        return true;
    } catch (const std::exception& e) {
        message_ = tr("The calibration %1 did not load: %2. The rig keeps its calibration.")
                       .arg(path, QString::fromStdString(e.what()));
        emit calibrationChanged(message_);
        return false;
    }
}

void RigPanel::showFrame(const LiveFrame& f) {
    // Measured over the frames the GUI received (frames it skipped count as well).
    double t = clock_.elapsed() / 1000.0;
    if (lastFrame_ >= 0 && f.index > lastFrame_ && t > 0) {
        double inst = double(f.index - lastFrame_) / t;
        fps_ = fps_ > 0 ? 0.8 * fps_ + 0.2 * inst : inst;
    }
    lastFrame_ = f.index;
    clock_.restart();
    source_->setText(f.source);
    resolution_->setText(QString("%1 x %2").arg(f.resolution.width()).arg(f.resolution.height()));
    rate_->setText(tr("%1 Hz configured, %2 Hz processed").arg(f.frameRate_hz, 0, 'f', 2).arg(fps_, 0, 'f', 2));
    if (calibrationFile_.isEmpty())
        calibration_->setText(tr("the simulated rig's own: focal %1 px, baseline %2 m, %3")
                                  .arg(f.focal_px, 0, 'f', 1)
                                  .arg(f.baseline_m, 0, 'f', 3)
                                  .arg(f.rectified ? tr("rectified") : tr("rectified on load")));
    armState_->setText(pause_->isChecked() ? tr("simulated arm: paused (holding)")
                       : f.armMoving       ? tr("simulated arm: moving")
                                           : tr("simulated arm: idle"));
    gripper_->setText(tr("x %1  y %2  z %3 m; roll %4  pitch %5  yaw %6 deg")
                          .arg(f.gripper_m.x(), 0, 'f', 3)
                          .arg(f.gripper_m.y(), 0, 'f', 3)
                          .arg(f.gripper_m.z(), 0, 'f', 3)
                          .arg(f.gripperRpy_deg.x(), 0, 'f', 1)
                          .arg(f.gripperRpy_deg.y(), 0, 'f', 1)
                          .arg(f.gripperRpy_deg.z(), 0, 'f', 1));
    motion_->setText(tr("square path, side %1 m, in the plane facing the cameras, at %2 m/s")
                         .arg(f.pathSide_m, 0, 'f', 2).arg(f.commandedSpeed_mps, 0, 'f', 2));
    limits_->setText(tr("workspace x %1..%2, y %3..%4, z %5..%6 m; at most %7 m/s")
                         .arg(f.workspaceMin_m.x(), 0, 'f', 2).arg(f.workspaceMax_m.x(), 0, 'f', 2)
                         .arg(f.workspaceMin_m.y(), 0, 'f', 2).arg(f.workspaceMax_m.y(), 0, 'f', 2)
                         .arg(f.workspaceMin_m.z(), 0, 'f', 2).arg(f.workspaceMax_m.z(), 0, 'f', 2)
                         .arg(f.maxSpeed_mps, 0, 'f', 2));
}

}  // namespace heft::ui
