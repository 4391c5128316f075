// The window's Teaching panel and its sessions: the database and object fields, the snapshot
// plan, arm training, teaching, resuming an object or adding a grasp.
#include "ui/main_window.h"

#include "hw/session/live_rig.h"
#include "ui/compact_form.h"
#include "ui/emergency_stop.h"
#include "ui/background.h"
#include "core/db/object_database.h"
#include "core/db/refine_stored.h"
#include "core/error.h"
#include "core/teach/refiner.h"
#include "hw/session/next_grasp.h"
#include "hw/session/teaching_session.h"
#include "hw/session/snapshot_plan.h"
#include "hw/sim/sim_session.h"
#include "hw/settings.h"
#include "ui/compare_panel.h"
#include "ui/counted.h"
#include "ui/experiment_runner.h"
#include "ui/labelling_panel.h"
#include "ui/label_colours.h"
#include "ui/live_engine.h"
#include "ui/point_cloud_view.h"
#include "ui/rgbd_panel.h"
#include "ui/rig_panel.h"
#include "ui/scene_of_frame.h"
#include "ui/settings_panel.h"
#include "ui/snapshot_review.h"
#include "ui/user_paths.h"
#include "ui/stereo_view.h"
#include <QAction>
#include <QElapsedTimer>
#include <QCloseEvent>
#include <QDateTime>
#include <QPlainTextEdit>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLineEdit>
#include <QListWidget>
#include <QPointer>
#include <QThread>
#include <QApplication>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <QDockWidget>
#include <QLabel>
#include <QMessageBox>
#include <QStatusBar>
#include <QToolBar>
#include <algorithm>

namespace heft::ui {

// The database, the snapshot plan, the camera rate and the motion: what the next session runs with.
QFormLayout* MainWindow::makeSessionForm(QWidget* panel) {
    auto* form = compactForm();
    // The database of the last run: an operator must not train into a new empty one unawares.
    database_ = new QLineEdit(QSettings().value("window/database", QDir(userDatabasesDir()).filePath("objects.heftdb")).toString(),
                              panel);
    connect(database_, &QLineEdit::textChanged, this, [](const QString& path) { QSettings().setValue("window/database", path); });
    auto* browse = new QPushButton(tr("..."), panel);
    connect(browse, &QPushButton::clicked, this, [this] {
        QString f = QFileDialog::getSaveFileName(this, tr("Object database"), database_->text(),
                                                 tr("Heft databases (*.heftdb)"), nullptr, QFileDialog::DontConfirmOverwrite);
        if (!f.isEmpty()) openDatabase(f);
    });
    auto* row = new QHBoxLayout;
    row->addWidget(database_);
    row->addWidget(browse);
    form->addRow(tr("Database"), row);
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
    // The simulated arm's motion: the paper's square learns one face; the turning motions turn the
    // wrist so that every side faces the camera (one all-aspect model per object).
    motion_ = new QComboBox(panel);
    motion_->setObjectName("teachingMotion");
    motion_->addItem(tr("Square"), "square");
    motion_->addItem(tr("Turn"), "turn");
    motion_->addItem(tr("All aspects"), "all-aspect");
    motion_->setItemData(0, tr("The paper's square: one face of the object"), Qt::ToolTipRole);
    motion_->setItemData(1, tr("The square, the wrist turning through a full turn: every side"), Qt::ToolTipRole);
    motion_->setItemData(2, tr("The turn, then a square tilting the top and the bottom towards the camera"), Qt::ToolTipRole);
    motion_->setToolTip(tr("The simulated arm's teaching motion (sim.motion); train the arm with the same one"));
    // It shows sim.motion: a value given on the command line (--set) wins over the remembered one.
    QString motion = QString::fromStdString(settings_.registry().get("sim.motion"));
    if (motion == "square") motion = QSettings().value("window/motion", "square").toString();
    motion_->setCurrentIndex(std::max(0, motion_->findData(motion)));
    settings_.registry().set("sim.motion", motion_->currentData().toString().toStdString());
    connect(motion_, &QComboBox::currentIndexChanged, this, [this] {
        QSettings().setValue("window/motion", motion_->currentData().toString());
        settings_.registry().set("sim.motion", motion_->currentData().toString().toStdString());
        showPlannedSnapshots();
    });
    connect(cameraRate_, &QCheckBox::toggled, this, &MainWindow::showPlannedSnapshots);
    showPlannedSnapshots();
    // One row for both, so that the panel still fits a 1280x800 screen.
    auto* sessionRow = new QHBoxLayout;
    sessionRow->addWidget(snapshots_, 1);
    sessionRow->addWidget(new QLabel(tr("Motion"), panel));
    sessionRow->addWidget(motion_, 1);
    form->addRow(tr("Snapshots"), sessionRow);
    return form;
}

// The database's objects, with what can be done to the selected one.
void MainWindow::addObjectList(QWidget* panel, QVBoxLayout* layout) {
    layout->addWidget(new QLabel(tr("Objects in the database:"), panel));
    objects_ = new QListWidget(panel);
    objects_->setIconSize(QSize(80, 60));
    layout->addWidget(objects_, 1);
    auto* actions = new QHBoxLayout;
    auto* rename = new QPushButton(tr("Rename..."), panel);
    auto* remove = new QPushButton(tr("Delete..."), panel);
    connect(rename, &QPushButton::clicked, this, [this] {
        auto* item = objects_->currentItem();
        if (!item || item->data(Qt::UserRole).toString().isEmpty()) return;
        bool ok = false;
        QString to = QInputDialog::getText(this, tr("Rename object"), tr("New name:"), QLineEdit::Normal,
                                           item->data(Qt::UserRole).toString(), &ok);
        if (ok) renameSelected(to);
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        auto* item = objects_->currentItem();
        if (!item || item->data(Qt::UserRole).toString().isEmpty()) return;
        if (QMessageBox::question(this, tr("Delete object"),
                                  tr("Delete '%1' and all its snapshots from the database? This cannot be undone.")
                                      .arg(item->data(Qt::UserRole).toString())) == QMessageBox::Yes)
            deleteSelected();
    });
    resumeButton_ = new QPushButton(tr("Resume"), panel);
    resumeButton_->setObjectName("resumeObject");
    resumeButton_->setToolTip(tr("Teach more snapshots into the selected incomplete object (its stored snapshots are kept)"));
    resumeButton_->setEnabled(false);
    connect(resumeButton_, &QPushButton::clicked, this, &MainWindow::resumeSelected);
    connect(objects_, &QListWidget::currentItemChanged, this, [this] { updateObjectActions(); });
    auto* review = new QPushButton(tr("Review..."), panel);
    review->setObjectName("reviewObject");
    review->setToolTip(tr("Each snapshot's features over its image: override labels, drop snapshots"));
    connect(review, &QPushButton::clicked, this, &MainWindow::reviewSelected);
    connect(objects_, &QListWidget::itemDoubleClicked, this, &MainWindow::reviewSelected);
    // The object's all-aspect model in the 3D view, in its own frame (issue 22).
    auto* model = new QPushButton(tr("3D model"), panel);
    model->setObjectName("showObjectModel");
    model->setToolTip(tr("The object's features in its own frame (the gripper's), coloured by snapshot"));
    connect(model, &QPushButton::clicked, this, &MainWindow::showSelectedModel);
    actions->addWidget(resumeButton_);
    actions->addWidget(review);
    actions->addWidget(rename);
    actions->addWidget(remove);
    layout->addLayout(actions);
    // A row of its own: one more button beside the four would widen the panel past a 1280x800 dock.
    auto* views = new QHBoxLayout;
    views->addWidget(model);
    views->addStretch(1);
    layout->addLayout(views);
}

QWidget* MainWindow::makeTeachingPanel() {
    auto* panel = new QWidget(this);
    auto* layout = new QVBoxLayout(panel);
    layout->addLayout(makeSessionForm(panel));
    trainButton_ = new QPushButton(tr("1. Train the arm (empty gripper)"), panel);
    connect(trainButton_, &QPushButton::clicked, this, &MainWindow::trainArm);
    layout->addWidget(trainButton_);
    auto* teachRow = new QHBoxLayout;
    object_ = new QLineEdit(panel);
    object_->setPlaceholderText(tr("name of the object in the gripper"));
    teachButton_ = new QPushButton(tr("2. Teach"), panel);
    connect(teachButton_, &QPushButton::clicked, this, &MainWindow::teachObject);
    connect(object_, &QLineEdit::returnPressed, this, &MainWindow::teachObject);
    teachRow->addWidget(object_);
    teachRow->addWidget(teachButton_);
    layout->addLayout(teachRow);
    // The name is the operator's; what the arm holds is the rig's: said beside it (issue 40: a
    // new name taught the simulated cube again without a word).
    held_ = new QLabel(panel);
    held_->setObjectName("heldObject");
    held_->setWordWrap(true);
    layout->addWidget(held_);
    refineButton_ = new QPushButton(tr("3. Refine across the taught objects"), panel);
    refineButton_->setObjectName("refine");
    connect(refineButton_, &QPushButton::clicked, this, [this] { refineObjects(); });
    layout->addWidget(refineButton_);
    progress_ = new QProgressBar(panel);
    progress_->setRange(0, 1);
    progress_->setValue(0);
    progress_->setFormat(tr("no session yet"));
    layout->addWidget(progress_);
    counts_ = new QLabel(panel);
    counts_->setWordWrap(true);
    layout->addWidget(counts_);
    addObjectList(panel, layout);
    return panel;
}

void MainWindow::startSession(bool armTraining, bool resume, std::optional<hw::sim::GraspAngles> grasp) {
    if (engine_->running()) engine_->stop();
    if (!armTraining && !resume) {
        // Refuse what would fail or overwrite before anything starts.
        QString name = object_->text().trimmed();
        try {
            if (databaseExists(database_->text())) {
                hw::TeachingRequest request;  // the session's own rule (hw/session/teaching_session.h)
                request.object = name.toStdString();
                hw::checkSessionDatabase(request, db::ObjectDatabase(database_->text().toStdString(), db::ObjectDatabase::Access::ReadOnly));
            }
        } catch (const std::exception& e) {
            lastMessage_ = QString::fromStdString(e.what());
            log(lastMessage_), showStatus(lastMessage_);
            emit sessionEnded(false);
            return;
        }
    }
    emergencyStopped_ = false;
    settingsPanel_->setEnabled(false);  // the engine reads the parameters while it runs
    log(armTraining ? tr("arm training started")
                    : (resume ? tr("resuming '%1': more snapshots into the same object") : tr("teaching '%1' started"))
                          .arg(object_->text().trimmed()));
    SessionPlan plan;
    plan.armTraining = armTraining;
    plan.resume = resume;
    plan.object = object_->text().trimmed();
    plan.database = database_->text();
    plan.maxSnapshots = snapshots_->value();
    plan.cameraRate = cameraRate_->isChecked();
    plan.grasp = grasp;
    if (hw::isLiveCamera(rig_->sourceSpec().toStdString())) {
        // A live camera teaches with the arm of the arm panel and its hand-eye file; the session
        // takes control of the arm, so the panel lets its own connection go.
        plan.source = rig_->sourceSpec(), plan.calib = rig_->calibrationFile();
        plan.arm = rig_->armSpec(), plan.handEye = rig_->handEyeFile();
        rig_->disconnectArm();
    }
    gripperPath_.clear();
    if (!isServerDatabase(plan.database)) QDir().mkpath(QFileInfo(plan.database).absolutePath());
    progress_->setRange(0, std::max(1, plannedSnapshots()));  // the session's own figure replaces it once it runs
    progress_->setValue(0);
    setBusy(true);
    engine_->startSession(plan);
}

void MainWindow::trainArm() { startSession(true); }

int MainWindow::plannedSnapshots() const {
    if (snapshots_->value() > 0) return snapshots_->value();
    if (rig_->sourceSpec() != "sim") return hw::sim::kSnapshotsPerPath;
    try {
        return hw::plannedSimSnapshots(settings_.snapshot, settings_.sim, cameraRate_->isChecked());
    } catch (const std::exception&) {
        return hw::sim::kSnapshotsPerPath;  // a scene that does not load: the session will say why
    }
}

// "Whole path (60)": what a session with no snapshot limit plans, as its progress bar will count.
void MainWindow::showPlannedSnapshots() {
    if (!snapshots_ || !motion_ || !cameraRate_ || !rig_) return;
    snapshots_->setSpecialValueText(tr("whole path (%1)").arg(plannedSnapshots()));
}

bool MainWindow::resumeSelected() {
    auto* item = objects_->currentItem();
    QString name = item ? item->data(Qt::UserRole).toString() : QString();
    if (name.isEmpty() || busy_ || !hasArmDatabase_) return false;
    object_->setText(name);
    std::optional<hw::sim::GraspAngles> grasp;  // another grasp of a taught object: the rig's next (hw/session/next_grasp.h)
    if (!item->data(kIncompleteRole).toBool()) {
        try {
            db::ObjectDatabase database(database_->text().toStdString(), db::ObjectDatabase::Access::ReadOnly);
            grasp = hw::nextAllSidesGrasp(settings_.sim, database, name.toStdString());
        } catch (const std::exception& e) {
            lastMessage_ = QString::fromStdString(e.what());
            log(lastMessage_), showStatus(lastMessage_);
            return false;
        }
        const QString how = !grasp ? QString()
                            : grasp->pitch_deg != 0 ? tr("tipped on its side by %1 deg").arg(grasp->pitch_deg)
                                                    : tr("turned by %1 deg").arg(grasp->yaw_deg);
        log((grasp ? tr("'%1' is taught: this session grips it %2, the first grasp none of its sessions was taught in")
                         .arg(name, how)
                   : tr("'%1' is taught: this session grips it as sim.grasp_yaw_deg and sim.grasp_pitch_deg hold it").arg(name)) +
            tr(", and registers it to its model by the points both see"));
    }
    startSession(false, true, grasp);
    return true;
}

void MainWindow::teachObject() {
    if (object_->text().trimmed().isEmpty()) {
        lastMessage_ = tr("Name the object in the gripper first");
        showStatus(lastMessage_);
        log(lastMessage_);
        emit sessionEnded(false);
        object_->setFocus();
        return;
    }
    startSession(false);
}

}  // namespace heft::ui
