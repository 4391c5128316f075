#include "ui/rig_panel.h"
#include "ui/compact_form.h"

#include "ui/background.h"

#include "core/calibration.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/settings.h"
#include "ui/calibration_dialog.h"
#include "ui/user_paths.h"

#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QTimer>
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
    layout->addWidget(buildCameraBox());
    layout->addWidget(buildArmBox());
    layout->addWidget(buildRealArmBox());
    armTimer_ = new QTimer(this);
    armTimer_->setInterval(100);
    connect(armTimer_, &QTimer::timeout, this, &RigPanel::updateDriverState);
    armTimer_->start();
    layout->addStretch(1);
    setRunning(false, false);
    clock_.start();
}


// The camera: what runs and how (source, resolution, rate, calibration), opening another source,
// calibrating, exposure and gain, start/stop, recording.
QGroupBox* RigPanel::buildCameraBox() {
    auto* camera = new QGroupBox(tr("Camera"), this);
    auto* cf = compactForm(camera);
    source_ = new QLabel(tr("simulated stereo rig (not started)"), camera);
    source_->setWordWrap(true);
    resolution_ = new QLabel(QString("%1 x %2").arg(settings_.sim.width).arg(settings_.sim.height), camera);
    resolution_->setWordWrap(true);
    rate_ = new QLabel("-", camera);
    rate_->setWordWrap(true);  // live values must not widen the dock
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
    auto* calibrate = new QPushButton(tr("Calibrate..."), camera);
    calibrate->setObjectName("calibrateCameras");
    connect(calibrate, &QPushButton::clicked, this, [this] { openCalibrationDialog()->show(); });
    QHBoxLayout* runRow = buildRunButtons(camera);
    QHBoxLayout* openRow = buildSourceChoice(camera);
    buildRecordButton(camera);
    QHBoxLayout* controls = buildCameraControls(camera);
    cf->addRow(tr("Open"), sourceSpec_);
    cf->addRow(QString(), openRow);
    cf->addRow(tr("Source"), source_);
    cf->addRow(tr("Resolution"), resolution_);
    cf->addRow(tr("Frame rate"), rate_);
    cf->addRow(tr("Calibration"), calibration_);
    cf->addRow(QString(), loadCalib);
    cf->addRow(QString(), calibrate);
    cf->addRow(tr("Exposure, gain"), exposure_);
    cf->addRow(QString(), controls);
    cf->addRow(QString(), runRow);
    cf->addRow(record_, recordState_);
    return camera;
}

QHBoxLayout* RigPanel::buildRunButtons(QWidget* camera) {
    auto* runRow = new QHBoxLayout;
    start_ = new QPushButton(tr("Start"), camera);
    stop_ = new QPushButton(tr("Stop"), camera);
    runRow->addWidget(start_);
    runRow->addWidget(stop_);
    connect(start_, &QPushButton::clicked, this, &RigPanel::startRequested);
    connect(stop_, &QPushButton::clicked, this, &RigPanel::stopRequested);
    return runRow;
}

// The source of the next start: typed, or a recording or EuRoC folder chosen.
QHBoxLayout* RigPanel::buildSourceChoice(QWidget* camera) {
    sourceSpec_ = new QComboBox(camera);
    sourceSpec_->setObjectName("sourceSpec");
    sourceSpec_->setEditable(true);
    sourceSpec_->addItems({"sim"});
    sourceSpec_->setToolTip(tr("sim, recording:DIR, euroc:DIR, middlebury:DIR, folder:DIR or uvc:DEV[,DEV] "
                               "(live cameras and folders use the calibration loaded below); applies at the next start"));
    auto emitSource = [this] { emit sourceChanged(sourceSpec(), calibrationFile_); };
    connect(sourceSpec_, &QComboBox::currentTextChanged, this, emitSource);
    auto* openRow = new QHBoxLayout;
    auto* openRecording = new QPushButton(tr("Recording..."), camera);
    auto* openEuroc = new QPushButton(tr("EuRoC..."), camera);
    for (auto [button, kind] : {std::pair{openRecording, QString("recording")}, std::pair{openEuroc, QString("euroc")}}) {
        connect(button, &QPushButton::clicked, this, [this, kind] {
            QString d = QFileDialog::getExistingDirectory(this, tr("Open a %1 folder").arg(kind), userRecordingsDir());
            if (!d.isEmpty()) setSourceSpec(kind + ":" + d);
        });
        openRow->addWidget(button);
    }
    return openRow;
}

void RigPanel::buildRecordButton(QWidget* camera) {
    record_ = new QPushButton(tr("Record"), camera);
    record_->setObjectName("record");
    record_->setCheckable(true);
    record_->setToolTip(tr("Record the running source (frames, times, arm states, calibration) into a new folder "
                           "under the recordings location; replay it with the source recording:DIR"));
    connect(record_, &QPushButton::toggled, this, [this](bool on) {
        if (on && !recording_) startRecording();
        else if (!on && recording_) stopRecording();
    });
    recordState_ = new QLabel(tr("not recording"), camera);
    recordState_->setObjectName("recordState");
    recordState_->setWordWrap(true);
}

QHBoxLayout* RigPanel::buildCameraControls(QWidget* camera) {
    auto* controls = new QHBoxLayout;
    exposureSpin_ = new QDoubleSpinBox(camera);
    gainSpin_ = new QDoubleSpinBox(camera);
    exposureSpin_->setObjectName("exposure");
    gainSpin_->setObjectName("gain");
    exposureSpin_->setRange(-1, 10000), gainSpin_->setRange(-1, 1000);
    exposureSpin_->setSpecialValueText(tr("auto")), gainSpin_->setSpecialValueText(tr("auto"));
    exposureSpin_->setValue(-1), gainSpin_->setValue(-1);
    exposureSpin_->setPrefix(tr("exposure ")), gainSpin_->setPrefix(tr("gain "));
    auto emitControls = [this] {
        emit cameraControlsChanged(exposureSpin_->value() < 0 ? NAN : exposureSpin_->value(),
                                   gainSpin_->value() < 0 ? NAN : gainSpin_->value());
    };
    connect(exposureSpin_, &QDoubleSpinBox::valueChanged, this, emitControls);
    connect(gainSpin_, &QDoubleSpinBox::valueChanged, this, emitControls);
    controls->addWidget(exposureSpin_);
    controls->addWidget(gainSpin_);
    return controls;
}

// The session's arm: its state, the gripper, the next session's path and speed, pause.
QGroupBox* RigPanel::buildArmBox() {
    auto* arm = new QGroupBox(tr("Arm"), this);
    auto* af = compactForm(arm);
    armState_ = new QLabel(tr("simulated arm: connected, idle"), arm);
    armState_->setWordWrap(true);
    gripper_ = new QLabel("-", arm);
    gripper_->setWordWrap(true);
    motion_ = new QLabel(tr("square path in the plane facing the cameras"), arm);
    motion_->setWordWrap(true);
    limits_ = new QLabel("-", arm);
    limits_->setWordWrap(true);
    // The speed and side of the next session's square path: the registry's parameters, their
    // limits the registry's (the workspace's speed limit still applies when the arm moves).
    speed_ = parameterSpin("sim.arm_speed_mps", 0.01, arm);
    speed_->setObjectName("armSpeed");
    side_ = parameterSpin("sim.path_side_m", 0.05, arm);
    side_->setObjectName("pathSide");
    side_->setSpecialValueText(tr("the scene's"));
    side_->setToolTip(tr("Side of the square path of the next session; the arm refuses a path that leaves its workspace. "
                         "Train the arm and teach with the same path."));
    pause_ = new QPushButton(tr("Pause"), arm);
    pause_->setObjectName("pauseArm");
    pause_->setCheckable(true);
    pause_->setToolTip(tr("Hold the session and the arm where they are; press again to go on"));
    connect(pause_, &QPushButton::toggled, this, [this](bool on) {
        pause_->setText(on ? tr("Continue") : tr("Pause"));
        emit pauseRequested(on);
    });
    af->addRow(tr("State"), armState_);
    af->addRow(tr("Gripper"), gripper_);
    af->addRow(tr("Motion"), motion_);
    af->addRow(tr("Path side"), side_);
    af->addRow(tr("Speed"), speed_);
    af->addRow(tr("Limits"), limits_);
    af->addRow(QString(), pause_);
    return arm;
}

// A real arm through its driver, and the hand-eye file a live camera teaches with.
QGroupBox* RigPanel::buildRealArmBox() {
    auto* real = new QGroupBox(tr("Real arm"), this);
    auto* rf = compactForm(real);
    driverSpec_ = new QLineEdit(real);
    driverSpec_->setObjectName("armDriver");
    driverSpec_->setPlaceholderText("jsonl:127.0.0.1:7070  or  ur:192.168.1.10");
    driverSpec_->setToolTip(tr("Heft's JSON-lines protocol (heft arm-server serves the simulated arm) or a Universal "
                               "Robots controller; every command is checked against driver.* limits before it is sent"));
    connectArm_ = new QPushButton(tr("Connect"), real);
    connectArm_->setObjectName("connectArm");
    connect(connectArm_, &QPushButton::clicked, this, [this] {
        if (driverArm_) disconnectArm();
        else connectArm(driverSpec_->text());
    });
    runArm_ = new QPushButton(tr("Run the square"), real);
    runArm_->setObjectName("runArmSquare");
    connect(runArm_, &QPushButton::clicked, this, [this] { runSquareOnArm(); });
    driverState_ = new QLabel(tr("not connected"), real);
    driverState_->setObjectName("driverState");
    driverState_->setWordWrap(true);
    auto* driverRow = new QHBoxLayout;
    driverRow->addWidget(driverSpec_, 1);
    driverRow->addWidget(connectArm_);
    rf->addRow(tr("Driver"), driverRow);
    handEye_ = new QLineEdit(real);
    handEye_->setObjectName("handEyeFile");
    handEye_->setPlaceholderText(tr("hand_eye.yml (heft calibrate-hand-eye)"));
    handEye_->setToolTip(tr("Where the camera stands in the arm's base frame: a live camera teaches with the arm "
                            "above and this file (Teach and Train the arm take them when the source is a live camera)"));
    rf->addRow(tr("Hand-eye"), handEye_);
    rf->addRow(tr("State"), driverState_);
    rf->addRow(QString(), runArm_);
    return real;
}

RigPanel::~RigPanel() {
    if (driverArm_) driverArm_->stop();
}

void RigPanel::setSourceSpec(const QString& spec) { sourceSpec_->setCurrentText(spec); }

QString RigPanel::sourceSpec() const {
    QString s = sourceSpec_->currentText().trimmed();
    return s.isEmpty() ? QString("sim") : s;
}

void RigPanel::startRecording(const QString& dirIn) {
    QString dir = dirIn;
    if (dir.isEmpty()) {
        QDir().mkpath(userRecordingsDir());
        dir = userRecordingsDir() + "/" + QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
    }
    recording_ = true;
    {
        QSignalBlocker block(record_);
        record_->setChecked(true);
    }
    record_->setText(tr("Stop recording"));
    recordState_->setText(tr("recording into %1 from the next frame").arg(dir));
    emit recordingRequested(dir);
}

void RigPanel::stopRecording() {
    recording_ = false;
    {
        QSignalBlocker block(record_);
        record_->setChecked(false);
    }
    record_->setText(tr("Record"));
    recordState_->setText(recordState_->text().replace(tr("recording into"), tr("recorded into")));
    emit recordingRequested(QString());
}

CalibrationDialog* RigPanel::openCalibrationDialog() {
    auto* d = new CalibrationDialog([this] { return std::pair{lastLeft_, lastRight_}; }, this);
    d->setAttribute(Qt::WA_DeleteOnClose);
    connect(d, &CalibrationDialog::saved, this, [this](const QString& path) { loadCalibration(path); });
    return d;
}

void RigPanel::connectArm(const QString& spec) {
    if (connecting_) return;  // one attempt at a time
    driverState_->setText(tr("connecting to %1 ...").arg(spec));
    connectArm_->setEnabled(false);
    hw::DriverParams params = settings_.driver;
    // Connecting may take up to driver.connect_timeout_s: never on the GUI thread.
    connecting_ = true;
    auto arm = std::make_shared<std::shared_ptr<hw::Arm>>();
    auto error = std::make_shared<QString>();
    runInBackground(this, [spec, params, arm, error] {
        try {
            *arm = hw::connectArm(spec.toStdString(), params);
        } catch (const std::exception& e) {
            *error = QString::fromStdString(e.what());
        }
    }, [this, arm, error, spec] {
        connecting_ = false;
        connectArm_->setEnabled(true);
        if (!*arm) {
            driverState_->setText(tr("not connected: %1").arg(*error));
            emit armMessage(tr("arm %1: %2").arg(spec, *error));
            return;
        }
        driverArm_ = std::move(*arm);
        connectArm_->setText(tr("Disconnect"));
        emit armMessage(tr("connected to %1").arg(QString::fromStdString(driverArm_->name())));
        updateDriverState();
    });
}

QString RigPanel::armSpec() const { return driverSpec_->text().trimmed(); }
QString RigPanel::handEyeFile() const { return handEye_->text().trimmed(); }
void RigPanel::setHandEyeFile(const QString& path) { handEye_->setText(path); }

void RigPanel::disconnectArm() {
    if (!driverArm_) return;
    driverArm_->stop();
    driverArm_.reset();
    connectArm_->setText(tr("Connect"));
    driverState_->setText(tr("not connected"));
}

bool RigPanel::runSquareOnArm() {
    if (!driverArm_) {
        driverState_->setText(tr("connect an arm first"));
        return false;
    }
    double side = side_->value() > 0 ? side_->value() : 0.2;
    hw::MotionCommand m = hw::squarePath(driverArm_->state().position_m, side, speed_->value());
    m.acceleration_mps2 = settings_.driver.acceleration_mps2;
    try {
        driverArm_->execute(m);
        emit armMessage(tr("square of %1 m at %2 m/s sent to the arm").arg(side).arg(speed_->value()));
        return true;
    } catch (const std::exception& e) {
        driverState_->setText(QString::fromStdString(e.what()));
        emit armMessage(QString::fromStdString(e.what()));
        return false;
    }
}

void RigPanel::emergencyStop() {
    if (driverArm_) {
        driverArm_->stop();
        emit armMessage(tr("EMERGENCY STOP sent to %1").arg(QString::fromStdString(driverArm_->name())));
    }
}

void RigPanel::updateDriverState() {
    runArm_->setEnabled(driverArm_ != nullptr);
    if (!driverArm_) return;
    // A heft-arm/1 server gives control to its first client; the others observe (their moves are
    // refused as busy): say which this is, and offer no motion to an observer.
    const auto* jsonl = dynamic_cast<const hw::JsonLinesArm*>(driverArm_.get());
    const bool observing = jsonl && jsonl->role() == "observe";
    runArm_->setEnabled(!observing);
    runArm_->setToolTip(observing ? tr("Another client controls this arm: this window observes it (Stop still works)") : QString());
    ArmState s = driverArm_->state();
    QString state = !driverArm_->connected() ? tr("disconnected: %1").arg(QString::fromStdString(driverArm_->fault()))
                    : driverArm_->busy()     ? tr("moving")
                                             : tr("standing");
    if (driverArm_->connected() && !driverArm_->fault().empty())
        state += " (" + QString::fromStdString(driverArm_->fault()) + ")";
    if (observing) state += tr(", observing (another client controls it)");
    driverState_->setText(tr("%1: %2; gripper x %3 y %4 z %5 m")
                              .arg(QString::fromStdString(driverArm_->name()), state)
                              .arg(s.position_m.x(), 0, 'f', 3).arg(s.position_m.y(), 0, 'f', 3)
                              .arg(s.position_m.z(), 0, 'f', 3));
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

// A spin box over one registry parameter: its range, unit and value from the registry, each change
// set through it (a refused value is said and the box shows the parameter again).
QDoubleSpinBox* RigPanel::parameterSpin(const char* name, double step, QWidget* parent) {
    auto& registry = settings_.registry();
    const ParamInfo& info = registry.info(name);
    auto* box = new QDoubleSpinBox(parent);
    box->setRange(std::isfinite(info.limits.min) ? info.limits.min : -1e9, std::isfinite(info.limits.max) ? info.limits.max : 1e9);
    box->setSingleStep(step);
    box->setDecimals(3);
    if (!info.unit.empty()) box->setSuffix(" " + QString::fromStdString(info.unit));
    box->setValue(std::stod(registry.get(name)));
    box->setToolTip(QString::fromStdString(info.description));
    connect(box, &QDoubleSpinBox::valueChanged, this, [this, box, name = std::string(name)](double v) {
        try {
            settings_.registry().set(name, QString::number(v, 'g', 12).toStdString());
        } catch (const std::exception& e) {
            emit armMessage(QString::fromStdString(e.what()));
            QSignalBlocker block(box);
            box->setValue(std::stod(settings_.registry().get(name)));
        }
    });
    return box;
}

bool RigPanel::loadCalibration(const QString& path) {
    try {
        StereoCalibration c = StereoCalibration::load(path.toStdString());
        // The simulated rig takes the calibration's camera, through the registry (all or nothing:
        // a calibration beyond the renderer's limits is refused by name).
        settings_.registry().setAssignments({"sim.focal_px=" + std::to_string(c.fx()), "sim.baseline_m=" + std::to_string(c.baseline_m()),
                                             "sim.width=" + std::to_string(c.imageSize().width),
                                             "sim.height=" + std::to_string(c.imageSize().height)});
        calibrationFile_ = path;
        calibration_->setText(tr("%1: %2 x %3, focal %4 px, baseline %5 m, %6; the simulated rig uses it from its next start")
                                  .arg(QFileInfo(path).fileName()).arg(c.imageSize().width).arg(c.imageSize().height)
                                  .arg(c.fx(), 0, 'f', 1).arg(c.baseline_m(), 0, 'f', 4)
                                  .arg(c.needsRemap() ? tr("raw images, rectified on load") : tr("rectified")));
        resolution_->setText(QString("%1 x %2").arg(c.imageSize().width).arg(c.imageSize().height));
        message_ = tr("calibration loaded from %1").arg(path);
        emit calibrationChanged(message_);
        emit sourceChanged(sourceSpec(), calibrationFile_);  // folder: and uvc: sources use it
        return true;
    } catch (const std::exception& e) {
        message_ = tr("The calibration %1 did not load: %2. The rig keeps its calibration.")
                       .arg(path, QString::fromStdString(e.what()));
        emit calibrationChanged(message_);
        return false;
    }
}

void RigPanel::showFrame(const LiveFrame& f) {
    // Over the last second of the frames the GUI received (frames it skipped count as well): in
    // a session the frames the engine processed, so a burst of deliveries never reads as more
    // than the camera's rate.
    const double t = clock_.elapsed() / 1000.0;
    const qint64 counted = f.processedFrames > 0 ? f.processedFrames : f.index;
    if (!recent_.empty() && counted < recent_.back().second) recent_.clear();  // a new session
    recent_.emplace_back(t, counted);
    while (recent_.size() > 2 && t - recent_[1].first >= 1.0) recent_.pop_front();
    const double span = t - recent_.front().first;
    if (span > 0.2) fps_ = double(counted - recent_.front().second) / span;
    lastLeft_ = f.left, lastRight_ = f.right;
    if (f.recordedFrames > 0)
        recordState_->setText(tr("recording into %1: %2 frames").arg(f.recordingDir).arg(f.recordedFrames));
    if (f.pairingError_ms >= 0 || !f.cameraState.isEmpty())
        exposure_->setText(tr("%1; the cameras deliver %2 Hz; stereo pairing error %3 ms")
                               .arg(f.cameraState).arg(f.cameraFps, 0, 'f', 1).arg(f.pairingError_ms, 0, 'f', 1));
    source_->setText(f.source);
    resolution_->setText(QString("%1 x %2").arg(f.resolution.width()).arg(f.resolution.height()));
    rate_->setText(tr("%1 Hz configured, %2 Hz processed").arg(f.frameRate_hz, 0, 'f', 2).arg(fps_, 0, 'f', 2));
    if (calibrationFile_.isEmpty())
        calibration_->setText(tr("the simulated rig's own: focal %1 px, baseline %2 m, %3")
                                  .arg(f.focal_px, 0, 'f', 1)
                                  .arg(f.baseline_m, 0, 'f', 3)
                                  .arg(f.rectified ? tr("rectified") : tr("rectified on load")));
    if (!f.hasArm) {
        armState_->setText(tr("this source has no arm (%1)").arg(f.source));
        return;
    }
    armState_->setText(pause_->isChecked() ? tr("simulated arm: paused (holding)")
                       : f.armMoving       ? tr("simulated arm: moving")
                                           : tr("simulated arm: idle"));
    gripper_->setText(tr("x %1  y %2  z %3 m;\nroll %4  pitch %5  yaw %6 deg")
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
