#include "ui/rig_panel.h"

#include "hw/settings.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QVBoxLayout>

namespace heft::ui {

RigPanel::RigPanel(hw::Settings& settings, QWidget* parent) : QWidget(parent), settings_(settings) {
    auto* layout = new QVBoxLayout(this);
    auto* camera = new QGroupBox(tr("Camera"), this);
    auto* cf = new QFormLayout(camera);
    source_ = new QLabel(tr("simulated stereo rig (not started)"), camera);
    source_->setWordWrap(true);
    resolution_ = new QLabel("-", camera);
    rate_ = new QLabel("-", camera);
    calibration_ = new QLabel("-", camera);
    cf->addRow(tr("Source"), source_);
    cf->addRow(tr("Resolution"), resolution_);
    cf->addRow(tr("Frame rate"), rate_);
    cf->addRow(tr("Calibration"), calibration_);
    layout->addWidget(camera);

    auto* arm = new QGroupBox(tr("Arm"), this);
    auto* af = new QFormLayout(arm);
    armState_ = new QLabel(tr("simulated arm: connected, idle"), arm);
    gripper_ = new QLabel("-", arm);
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
    af->addRow(tr("State"), armState_);
    af->addRow(tr("Gripper"), gripper_);
    af->addRow(tr("Motion"), new QLabel(tr("square path in the camera-facing plane"), arm));
    af->addRow(tr("Speed"), speed_);
    af->addRow(tr("Limits"), limits_);
    layout->addWidget(arm);
    layout->addStretch(1);
    clock_.start();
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
    calibration_->setText(tr("focal %1 px, baseline %2 m, %3")
                              .arg(f.focal_px, 0, 'f', 1)
                              .arg(f.baseline_m, 0, 'f', 3)
                              .arg(f.rectified ? tr("rectified") : tr("rectified on load")));
    armState_->setText(f.armMoving ? tr("simulated arm: moving") : tr("simulated arm: idle"));
    gripper_->setText(QString("x %1  y %2  z %3 m")
                          .arg(f.gripper_m.x(), 0, 'f', 3)
                          .arg(f.gripper_m.y(), 0, 'f', 3)
                          .arg(f.gripper_m.z(), 0, 'f', 3));
    limits_->setText(tr("workspace x %1..%2, y %3..%4, z %5..%6 m; at most %7 m/s (commanded %8)")
                         .arg(f.workspaceMin_m.x(), 0, 'f', 2).arg(f.workspaceMax_m.x(), 0, 'f', 2)
                         .arg(f.workspaceMin_m.y(), 0, 'f', 2).arg(f.workspaceMax_m.y(), 0, 'f', 2)
                         .arg(f.workspaceMin_m.z(), 0, 'f', 2).arg(f.workspaceMax_m.z(), 0, 'f', 2)
                         .arg(f.maxSpeed_mps, 0, 'f', 2).arg(f.commandedSpeed_mps, 0, 'f', 2));
}

}  // namespace heft::ui
