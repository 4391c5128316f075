#include "ui/teaching_controller.h"

#include "core/db/object_database.h"
#include "hw/session/live_rig.h"
#include "hw/session/next_grasp.h"
#include "hw/session/snapshot_plan.h"
#include "hw/session/teaching_session.h"
#include "hw/settings.h"
#include "hw/sim/sim_session.h"
#include "ui/compact_form.h"
#include "ui/database_controller.h"
#include "ui/live_engine.h"
#include "ui/rig_panel.h"
#include "ui/user_paths.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>

namespace heft::ui {

TeachingController::TeachingController(hw::Settings& settings, LiveEngine* engine, RigPanel* rig, DatabaseController* database,
                                       QWidget* window)
    : QObject(window), settings_(settings), engine_(engine), rig_(rig), database_(database), window_(window) {
    connect(database_, &DatabaseController::refreshed, this, [this] { setBusy(busy_); });
}

// The simulated arm's motion: the paper's square learns one face; the turning motions turn the
// wrist so that every side faces the camera (one all-aspect model per object).
QComboBox* TeachingController::makeMotionChoice(QWidget* panel) {
    auto* motion = new QComboBox(panel);
    motion->setObjectName("teachingMotion");
    motion->addItem(tr("Square"), "square");
    motion->addItem(tr("Turn"), "turn");
    motion->addItem(tr("All aspects"), "all-aspect");
    motion->setItemData(0, tr("The paper's square: one face of the object"), Qt::ToolTipRole);
    motion->setItemData(1, tr("The square, the wrist turning through a full turn: every side"), Qt::ToolTipRole);
    motion->setItemData(2, tr("The turn, then a square tilting the top and the bottom towards the camera"), Qt::ToolTipRole);
    motion->setToolTip(tr("The simulated arm's teaching motion (sim.motion); train the arm with the same one"));
    // It shows sim.motion: a value given on the command line (--set) wins over the remembered one.
    QString current = QString::fromStdString(settings_.registry().get("sim.motion"));
    if (current == "square") current = QSettings().value("window/motion", "square").toString();
    motion->setCurrentIndex(std::max(0, motion->findData(current)));
    settings_.registry().set("sim.motion", motion->currentData().toString().toStdString());
    connect(motion, &QComboBox::currentIndexChanged, this, [this, motion] {
        QSettings().setValue("window/motion", motion->currentData().toString());
        settings_.registry().set("sim.motion", motion->currentData().toString().toStdString());
        showPlannedSnapshots();
    });
    return motion;
}

// The database, the snapshot plan, the camera rate and the motion: what the next session runs with.
QFormLayout* TeachingController::makeSessionForm(QWidget* panel) {
    auto* form = compactForm();
    form->addRow(tr("Database"), database_->makePathRow(panel));
    snapshots_ = new QSpinBox(panel);
    snapshots_->setRange(0, 100);
    snapshots_->setSpecialValueText(tr("whole path"));  // with its count: showPlannedSnapshots
    // The simulated rig as a camera: frames at its own rate, in real time, those the engine cannot
    // take in time dropped (and counted in the status bar); off, every frame of the paper's
    // 18-snapshot square is processed however long it takes.
    cameraRate_ = new QCheckBox(tr("Camera rate (real time, drops frames)"), panel);
    cameraRate_->setObjectName("cameraRate");
    cameraRate_->setToolTip(tr("Deliver the simulated rig's frames at sim.frame_rate_hz as they come, as a camera "
                               "does: frames the engine cannot take in time are dropped, oldest first, and counted"));
    cameraRate_->setChecked(QSettings().value("window/cameraRate", false).toBool());
    connect(cameraRate_, &QCheckBox::toggled, this, [](bool on) { QSettings().setValue("window/cameraRate", on); });
    form->addRow(QString(), cameraRate_);
    motion_ = makeMotionChoice(panel);
    connect(cameraRate_, &QCheckBox::toggled, this, &TeachingController::showPlannedSnapshots);
    showPlannedSnapshots();
    // One row for both, so that the panel still fits a 1280x800 screen.
    auto* sessionRow = new QHBoxLayout;
    sessionRow->addWidget(snapshots_, 1);
    sessionRow->addWidget(new QLabel(tr("Motion"), panel));
    sessionRow->addWidget(motion_, 1);
    form->addRow(tr("Snapshots"), sessionRow);
    return form;
}

QWidget* TeachingController::makePanel() {
    auto* panel = new QWidget(window_);
    auto* layout = new QVBoxLayout(panel);
    layout->addLayout(makeSessionForm(panel));
    train_ = new QPushButton(tr("1. Train the arm (empty gripper)"), panel);
    connect(train_, &QPushButton::clicked, this, &TeachingController::trainArm);
    layout->addWidget(train_);
    auto* teachRow = new QHBoxLayout;
    object_ = new QLineEdit(panel);
    object_->setPlaceholderText(tr("name of the object in the gripper"));
    teach_ = new QPushButton(tr("2. Teach"), panel);
    connect(teach_, &QPushButton::clicked, this, &TeachingController::teachObject);
    connect(object_, &QLineEdit::returnPressed, this, &TeachingController::teachObject);
    teachRow->addWidget(object_);
    teachRow->addWidget(teach_);
    layout->addLayout(teachRow);
    // The name is the operator's; what the arm holds is the rig's: said beside it (issue 40: a
    // new name taught the simulated cube again without a word).
    held_ = new QLabel(panel);
    held_->setObjectName("heldObject");
    held_->setWordWrap(true);
    layout->addWidget(held_);
    refine_ = new QPushButton(tr("3. Refine across the taught objects"), panel);
    refine_->setObjectName("refine");
    connect(refine_, &QPushButton::clicked, this, &TeachingController::refineRequested);
    layout->addWidget(refine_);
    progress_ = new QProgressBar(panel);
    progress_->setRange(0, 1);
    progress_->setValue(0);
    progress_->setFormat(tr("no session yet"));
    layout->addWidget(progress_);
    counts_ = new QLabel(panel);
    counts_->setWordWrap(true);
    layout->addWidget(counts_);
    database_->addObjectList(panel, layout);
    showHeldObject();
    return panel;
}

void TeachingController::setBusy(bool busy) {
    busy_ = busy;
    object_->setEnabled(!busy);  // the name of the object in the gripper cannot change mid-session
    train_->setEnabled(!busy);
    motion_->setEnabled(!busy);  // sim.motion: a running session's rig was built with it
    teach_->setEnabled(!busy && database_->hasArmDatabase());  // teaching needs the arm's features first
    refine_->setEnabled(!busy);
    database_->setBusy(busy);
}

void TeachingController::showParameters() {
    // The motion choice shows the parameter it sets.
    if (int i = motion_->findData(QString::fromStdString(settings_.registry().get("sim.motion"))); i >= 0) motion_->setCurrentIndex(i);
    showHeldObject();
    showPlannedSnapshots();
}

void TeachingController::showHeldObject() {
    if (!held_) return;
    if (rig_->sourceSpec() != "sim") {
        held_->setText(tr("In the gripper: whatever the real gripper holds"));
        return;
    }
    const QString object = QString::fromStdString(settings_.sim.object);
    held_->setText(object == "none" ? tr("In the simulated gripper: nothing (sim.object)")
                                    : tr("In the simulated gripper: the %1 (sim.object, object %2 of the set; Settings)")
                                          .arg(object).arg(settings_.sim.object_index));
}

int TeachingController::plannedSnapshots() const {
    if (snapshots_->value() > 0) return snapshots_->value();
    if (rig_->sourceSpec() != "sim") return hw::sim::kSnapshotsPerPath;
    try {
        return hw::plannedSimSnapshots(settings_.snapshot, settings_.sim, cameraRate_->isChecked());
    } catch (const std::exception&) {
        return hw::sim::kSnapshotsPerPath;  // a scene that does not load: the session will say why
    }
}

// "Whole path (60)": what a session with no snapshot limit plans, as its progress bar will count.
void TeachingController::showPlannedSnapshots() {
    if (!snapshots_ || !motion_ || !cameraRate_) return;
    snapshots_->setSpecialValueText(tr("whole path (%1)").arg(plannedSnapshots()));
}

void TeachingController::startSession(bool armTraining, bool resume, std::optional<hw::sim::GraspAngles> grasp) {
    if (engine_->running()) engine_->stop();
    const QString name = object_->text().trimmed();
    if (!armTraining && !resume) {
        // Refuse what would fail or overwrite before anything starts.
        try {
            if (databaseExists(database_->path())) {
                hw::TeachingRequest request;  // the session's own rule (hw/session/teaching_session.h)
                request.object = name.toStdString();
                hw::checkSessionDatabase(request, db::ObjectDatabase(database_->path().toStdString(), db::ObjectDatabase::Access::ReadOnly));
            }
        } catch (const std::exception& e) {
            return emit refused(QString::fromStdString(e.what()));
        }
    }
    SessionPlan plan;
    plan.armTraining = armTraining, plan.resume = resume, plan.grasp = grasp;
    plan.object = name, plan.database = database_->path();
    plan.maxSnapshots = snapshots_->value(), plan.cameraRate = cameraRate_->isChecked();
    if (hw::isLiveCamera(rig_->sourceSpec().toStdString())) {
        // A live camera teaches with the arm of the arm panel and its hand-eye file; the session
        // takes control of the arm, so the panel lets its own connection go.
        plan.source = rig_->sourceSpec(), plan.calib = rig_->calibrationFile();
        plan.arm = rig_->armSpec(), plan.handEye = rig_->handEyeFile();
        rig_->disconnectArm();
    }
    if (!isServerDatabase(plan.database)) QDir().mkpath(QFileInfo(plan.database).absolutePath());
    progress_->setRange(0, std::max(1, plannedSnapshots()));  // the session's own figure replaces it once it runs
    progress_->setValue(0);
    emit starting(armTraining ? tr("arm training started")
                              : (resume ? tr("resuming '%1': more snapshots into the same object") : tr("teaching '%1' started")).arg(name));
    engine_->startSession(plan);
}

void TeachingController::trainArm() { startSession(true); }

bool TeachingController::resume(const QString& name, bool incomplete) {
    object_->setText(name);
    std::optional<hw::sim::GraspAngles> grasp;  // another grasp of a taught object: the rig's next (hw/session/next_grasp.h)
    if (!incomplete) {
        try {
            db::ObjectDatabase database(database_->path().toStdString(), db::ObjectDatabase::Access::ReadOnly);
            grasp = hw::nextAllSidesGrasp(settings_.sim, database, name.toStdString());
        } catch (const std::exception& e) {
            emit failed(QString::fromStdString(e.what()));
            return false;
        }
        const QString how = !grasp ? QString()
                            : grasp->pitch_deg != 0 ? tr("tipped on its side by %1 deg").arg(grasp->pitch_deg)
                                                    : tr("turned by %1 deg").arg(grasp->yaw_deg);
        emit logged((grasp ? tr("'%1' is taught: this session grips it %2, the first grasp none of its sessions was taught in")
                                 .arg(name, how)
                           : tr("'%1' is taught: this session grips it as sim.grasp_yaw_deg and sim.grasp_pitch_deg hold it").arg(name)) +
                    tr(", and registers it to its model by the points both see"));
    }
    startSession(false, true, grasp);
    return true;
}

void TeachingController::teachObject() {
    if (object_->text().trimmed().isEmpty()) {
        emit refused(tr("Name the object in the gripper first"));
        object_->setFocus();
        return;
    }
    startSession(false);
}

}  // namespace heft::ui
