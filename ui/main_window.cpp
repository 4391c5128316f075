#include "ui/main_window.h"
#include "ui/compact_form.h"
#include "ui/emergency_stop.h"

#include "ui/background.h"

#include "core/db/object_database.h"
#include "core/db/refine_stored.h"
#include "core/error.h"
#include "core/teach/refiner.h"
#include "hw/session/next_grasp.h"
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

MainWindow::MainWindow(hw::Settings& settings, QWidget* parent) : QMainWindow(parent), settings_(settings) {
    setWindowTitle(tr("Heft"));
    view_ = new StereoView(this);
    setCentralWidget(view_);
    // Tabs above the docks: a panel's own buttons at its foot are never mistaken for, or hidden by, the tab bar.
    setTabPosition(Qt::AllDockWidgetAreas, QTabWidget::North);
    engine_ = new LiveEngine(settings, this);
    cloud_ = new PointCloudView(this);
    // In this order: a later part connects to what an earlier one made.
    buildDocks();
    connectRigPanel();
    buildSessionToolBar();
    buildFileMenu();
    buildViewMenu();
    buildToolsMenu();
    buildExperimentsMenu();
    buildHelpMenu();
    connectEngine();
    refreshDatabase();
    QSettings saved;
    restoredLayout_ = restoreGeometry(saved.value("window/geometry").toByteArray());
    if (!restoreState(saved.value("window/state").toByteArray())) showFirstDocks();
    if (auto* session = findChild<QToolBar*>("sessionToolBar")) session->show();
}

// The operator's first screen: teaching on the left, the 3D view on the right (the RGB-D dock of
// the second paper, labelling and comparison are a tab or a menu away).
void MainWindow::showFirstDocks() {
    for (const char* name : {"dockTeaching", "dock3d"})
        if (auto* dock = findChild<QDockWidget*>(name)) dock->show(), dock->raise();
    sizeDocksOnShow_ = true;  // once the window has its size (showEvent)
}

void MainWindow::showEvent(QShowEvent* e) {
    QMainWindow::showEvent(e);
    if (!sizeDocksOnShow_) return;
    sizeDocksOnShow_ = false;
    // Without a saved layout: the side docks take a fair share, the live view the rest.
    constexpr double kLeftShare = 0.24, kRightShare = 0.30;
    auto* left = findChild<QDockWidget*>("dockTeaching");
    auto* right = findChild<QDockWidget*>("dock3d");
    resizeDocks({left, right}, {int(kLeftShare * width()), int(kRightShare * width())}, Qt::Horizontal);
}

// The docks around the stereo view: 3D view, review, teaching, camera and arm, settings, log,
// labelling, comparison, RGB-D.
void MainWindow::buildDocks() {
    cloud_->setMinimumSize(240, 200);
    auto* cloudPanel = new QWidget(this);
    auto* cloudLayout = new QVBoxLayout(cloudPanel);
    cloudLayout->setContentsMargins(0, 0, 0, 0);
    cloudLayout->addWidget(cloud_, 1);
    legend3d_ = new QLabel(cloudPanel);
    legend3d_->setObjectName("legend3d");
    legend3d_->setWordWrap(true);
    legend3d_->setTextFormat(Qt::RichText);
    legend3d_->setText(liveLegend());
    cloudLayout->addWidget(legend3d_);
    pickInfo_ = new QLabel(tr("Click a point to see its feature; drag to rotate, wheel to zoom"), cloudPanel);
    pickInfo_->setWordWrap(true);
    cloudLayout->addWidget(pickInfo_);
    addDock(tr("3D view"), "dock3d", cloudPanel, Qt::RightDockWidgetArea);
    connect(cloud_, &PointCloudView::picked, this, [this](int index) {
        if (!modelShown_) pickInfo_->setText(describePoint(index));  // a model's points are not the last frame's
    });
    review_ = new SnapshotReview(this);
    reviewDock_ = addDock(tr("Review"), "dockReview", review_, Qt::RightDockWidgetArea);
    connect(review_, &SnapshotReview::saved, this, [this](const QString& m) {
        lastMessage_ = m;
        log(m);
        refreshDatabase();
    });
    addDock(tr("Teaching"), "dockTeaching", makeTeachingPanel(), Qt::LeftDockWidgetArea);
    rig_ = new RigPanel(settings_, this);
    auto* rigDock = addDock(tr("Camera and arm"), "dockRig", rig_, Qt::LeftDockWidgetArea);
    settingsPanel_ = new SettingsPanel(settings_, this);
    auto* settingsDock = addDock(tr("Settings"), "dockSettings", settingsPanel_, Qt::RightDockWidgetArea);
    log_ = new QPlainTextEdit(this);
    log_->setReadOnly(true);
    log_->setMaximumBlockCount(2000);
    auto* logDock = addDock(tr("Log"), "dockLog", log_, Qt::BottomDockWidgetArea);
    resizeDocks({logDock}, {110}, Qt::Vertical);  // the stereo view gets the height (until the layout is restored)
    tabifyDockWidget(rigDock, findChild<QDockWidget*>("dockTeaching"));
    tabifyDockWidget(settingsDock, findChild<QDockWidget*>("dock3d"));
    tabifyDockWidget(findChild<QDockWidget*>("dock3d"), reviewDock_);
    // Labelling and comparison: modes of the window, as docks (Tools menu).
    labelling_ = new LabellingPanel(this);
    labellingDock_ = addDock(tr("Labelling"), "dockLabelling", labelling_, Qt::RightDockWidgetArea);
    compare_ = new ComparePanel(settings_, this);
    compareDock_ = addDock(tr("Compare"), "dockCompare", compare_, Qt::RightDockWidgetArea);
    rgbd_ = new RgbdPanel(settings_, this);
    auto* rgbdDock = addDock(tr("RGB-D"), "dockRgbd", rgbd_, Qt::RightDockWidgetArea);
    tabifyDockWidget(reviewDock_, labellingDock_);
    tabifyDockWidget(labellingDock_, compareDock_);
    tabifyDockWidget(compareDock_, rgbdDock);
    rgbd_->setDatabase(database_->text());
    connect(database_, &QLineEdit::textChanged, rgbd_, &RgbdPanel::setDatabase);
    connect(rgbd_, &RgbdPanel::messageChanged, this, [this](const QString& m) { log(m), showStatus(m); });
    connect(rgbd_, &RgbdPanel::objectsLearned, this, [this] { refreshDatabase(); });
    connect(labelling_, &LabellingPanel::messageChanged, this, [this](const QString& m) { log(m), showStatus(m); });
    connect(compare_, &ComparePanel::finished, this, [this](bool ok, const QString& m) {
        lastMessage_ = m;
        log(ok ? tr("comparison: %1").arg(m) : tr("comparison refused: %1").arg(m));
    });
}

void MainWindow::connectRigPanel() {
    connect(rig_, &RigPanel::startRequested, this, &MainWindow::start);
    connect(rig_, &RigPanel::stopRequested, this, &MainWindow::stop);
    connect(rig_, &RigPanel::sourceChanged, this, [this](const QString& spec, const QString& calib) {
        engine_->setSource(spec, calib);
        log(tr("source for the next start: %1").arg(spec));
    });
    connect(rig_, &RigPanel::recordingRequested, this, [this](const QString& dir) {
        engine_->setRecording(dir);
        log(dir.isEmpty() ? tr("recording stopped") : tr("recording into %1").arg(dir));
    });
    connect(rig_, &RigPanel::cameraControlsChanged, this,
            [this](double exposure, double gain) { engine_->setCameraControls(exposure, gain); });
    connect(rig_, &RigPanel::armMessage, this, [this](const QString& m) { log(m); });
    connect(rig_, &RigPanel::pauseRequested, this, &MainWindow::setPaused);
    connect(rig_, &RigPanel::calibrationChanged, this, [this](const QString& m) {
        lastMessage_ = m;
        log(m), showStatus(m);
    });
    connect(settingsPanel_, &SettingsPanel::refused, this, [this](const QString& m) { log(m), showStatus(m); });
    connect(settingsPanel_, &SettingsPanel::changed, this, &MainWindow::showHeldObject);
    connect(rig_, &RigPanel::sourceChanged, this, &MainWindow::showHeldObject);
    connect(settingsPanel_, &SettingsPanel::changed, this, &MainWindow::showPlannedSnapshots);
    connect(rig_, &RigPanel::sourceChanged, this, &MainWindow::showPlannedSnapshots);
    showHeldObject();
    showPlannedSnapshots();
}

void MainWindow::showHeldObject() {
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

// Start, Stop, Pause, Recognize, correspondences, and the emergency stop.
void MainWindow::buildSessionToolBar() {
    auto* bar = addToolBar(tr("Session"));
    bar->setObjectName("sessionToolBar");  // saveState() keys the layout by it
    startAction_ = bar->addAction(tr("Start"), this, &MainWindow::start);
    stopAction_ = bar->addAction(tr("Stop"), this, &MainWindow::stop);
    pause_ = bar->addAction(tr("Pause"));
    pause_->setCheckable(true);
    pause_->setEnabled(false);
    pause_->setToolTip(tr("Hold the session and the arm; press again to go on"));
    connect(pause_, &QAction::toggled, this, &MainWindow::setPaused);
    recognize_ = bar->addAction(tr("Recognize"));
    recognize_->setCheckable(true);
    recognize_->setToolTip(tr("Preview: find the database's objects in every frame"));
    auto* matches = bar->addAction(tr("Show correspondences"));
    matches->setCheckable(true);
    matches->setChecked(false);
    connect(matches, &QAction::toggled, view_, &StereoView::setShowMatches);
    stopAction_->setEnabled(false);
    // Start and Stop stay: the toolbar is not in the context menu's list, and comes back if a
    // saved layout had it hidden (the constructor shows it after restoreState).
    bar->toggleViewAction()->setVisible(false);
    emergency_ = new EmergencyStop(this, [this] { emergencyStop(); });
}

// The engine's signals, and the status bar that shows them.
void MainWindow::connectEngine() {
    connect(engine_, &LiveEngine::sessionFinished, this, [this](const QString& msg) {
        lastMessage_ = msg;
        log(msg);
        showStatus(emergencyStopped_ ? tr("Emergency stop: %1").arg(msg) : msg);
        // A session started after a stop, before this (queued) end of the stopped one arrived,
        // keeps the window busy: the stop stays armed and Start off while it runs.
        if (!engine_->running()) setBusy(false);
        refreshDatabase();
        emit sessionEnded(true);
    }, Qt::QueuedConnection);
    stats_ = new QLabel(tr("Simulated rig ready"), this);
    // Long per-frame statistics must not widen the window: the label is cut at the window's edge
    // (the whole text in its tooltip).
    stats_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    statusBar()->addWidget(stats_, 1);
    connect(engine_, &LiveEngine::frameAvailable, this, &MainWindow::onFrameAvailable, Qt::QueuedConnection);
    connect(engine_, &LiveEngine::objectStored, this, [this](const QString& object) {
        // The operator reviews what was just stored: labels to override, snapshots to drop.
        if (review_->load(database_->text(), object)) {
            reviewDock_->show(), reviewDock_->raise();
            log(tr("review the %1 snapshots of '%2' (Snapshot review), then Save review").arg(review_->snapshotCount()).arg(object));
        } else {
            log(review_->message());
        }
    }, Qt::QueuedConnection);
    connect(engine_, &LiveEngine::sessionNote, this, [this](const QString& line) { log(line), showStatus(line); }, Qt::QueuedConnection);
    connect(engine_, &LiveEngine::failed, this, [this](const QString& msg) {
        stop();
        lastMessage_ = msg;
        log(tr("error: %1").arg(msg));
        showStatus(msg);
        setBusy(false);
        emit sessionEnded(false);
        if (!qEnvironmentVariableIsSet("HEFT_NO_DIALOGS")) QMessageBox::critical(this, tr("Heft"), msg);
    }, Qt::QueuedConnection);
}

MainWindow::~MainWindow() { engine_->stop(); }

QDockWidget* MainWindow::addDock(const QString& title, const char* name, QWidget* w, Qt::DockWidgetArea area) {
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name);
    if (qobject_cast<QAbstractScrollArea*>(w)) {
        dock->setWidget(w);  // scrolls itself (the log)
    } else {
        // A panel taller or wider than the dock scrolls, rather than pushing the window off a small screen.
        auto* scroll = new QScrollArea(dock);
        scroll->setWidgetResizable(true);
        scroll->setFrameShape(QFrame::NoFrame);
        scroll->setWidget(w);
        // As wide as the panel needs, up to a share of a small screen: only what is wider scrolls sideways.
        constexpr int kMaxDockMinimum_px = 360;
        scroll->setMinimumWidth(std::min(w->minimumSizeHint().width() + scroll->verticalScrollBar()->sizeHint().width(),
                                         kMaxDockMinimum_px));
        dock->setWidget(scroll);
    }
    addDockWidget(area, dock);
    return dock;
}

bool MainWindow::setParameter(const QString& assignment) {
    try {
        settings_.registry().setAssignment(assignment.toStdString());
        log(tr("set %1").arg(assignment));
        // The Teaching panel's motion choice shows the parameter it sets.
        if (int i = motion_->findData(QString::fromStdString(settings_.registry().get("sim.motion"))); i >= 0)
            motion_->setCurrentIndex(i);
        showHeldObject();
        showPlannedSnapshots();
        return true;
    } catch (const std::exception& e) {
        lastMessage_ = QString::fromStdString(e.what());
        log(lastMessage_);
        return false;
    }
}

void MainWindow::log(const QString& line) {
    log_->appendPlainText(QDateTime::currentDateTime().toString("hh:mm:ss  ") + line);
}

void MainWindow::closeEvent(QCloseEvent* e) {
    // No question while the arm moves (a dialog would hold the window, and the arm would go on
    // behind it): closing stops first, as the emergency stop does; what was stored is kept and
    // the session marked incomplete (Resume goes on with it).
    if (engine_->running()) emergencyStop();
    engine_->stop();
    QSettings saved;
    saved.setValue("window/geometry", saveGeometry());
    saved.setValue("window/state", saveState());
    e->accept();
}

void MainWindow::start() {
    emergencyStopped_ = false;
    showLiveScene();
    engine_->start(recognize_->isChecked() ? database_->text() : QString());
    startAction_->setEnabled(false);
    stopAction_->setEnabled(true);
    pause_->setEnabled(true);
    rig_->setRunning(true, false);
}

void MainWindow::stop() {
    engine_->stop();
    if (refineCancel_) *refineCancel_ = true;
    experiments_->cancel();
    startAction_->setEnabled(true);
    stopAction_->setEnabled(false);
    {
        QSignalBlocker block(pause_);
        pause_->setChecked(false);
        showPaused(false);
    }
    pause_->setEnabled(false);
    rig_->setRunning(false, false);
}

void MainWindow::showPaused(bool paused) {
    pause_->setText(paused ? tr("Continue") : tr("Pause"));
    pause_->setToolTip(paused ? tr("The session and the arm hold: press to go on") : tr("Hold the session and the arm; press again to go on"));
}

void MainWindow::setPaused(bool paused) {
    if (!engine_->running()) paused = false;
    engine_->setPaused(paused);
    {
        QSignalBlocker block(pause_);
        pause_->setChecked(paused);
    }
    showPaused(paused);
    rig_->setRunning(engine_->running(), paused);
    log(paused ? tr("paused: the session and the arm hold") : tr("resumed"));
}

QWidget* MainWindow::makeTeachingPanel() {
    auto* panel = new QWidget(this);
    auto* layout = new QVBoxLayout(panel);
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
    layout->addLayout(form);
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
    return panel;
}

void MainWindow::setBusy(bool busy) {
    if (!busy && settingsPanel_) settingsPanel_->setEnabled(true);
    busy_ = busy;
    emergency_->setArmed(busy);
    object_->setEnabled(!busy);  // the name of the object in the gripper cannot change mid-session
    trainButton_->setEnabled(!busy);
    motion_->setEnabled(!busy);  // sim.motion: a running session's rig was built with it
    teachButton_->setEnabled(!busy && hasArmDatabase_);  // teaching needs the arm's features first
    refineButton_->setEnabled(!busy);
    updateObjectActions();
    startAction_->setEnabled(!busy);
    stopAction_->setEnabled(busy);
    pause_->setEnabled(busy);
    rig_->setRunning(busy, false);
    if (!busy) {
        QSignalBlocker block(pause_);
        pause_->setChecked(false);
        showPaused(false);
    }
}

void MainWindow::startSession(bool armTraining, bool resume, std::optional<hw::sim::GraspAngles> grasp) {
    if (engine_->running()) engine_->stop();
    if (!armTraining && !resume) {
        // Refuse what would fail or overwrite before anything starts.
        QString name = object_->text().trimmed();
        try {
            if (QFileInfo::exists(database_->text())) {
                db::ObjectDatabase database(database_->text().toStdString(), db::ObjectDatabase::Access::ReadOnly);
                if (database.taught(name.toStdString())) {
                    lastMessage_ = tr("The database already holds an object named '%1': choose another name").arg(name);
                    log(lastMessage_), showStatus(lastMessage_);
                    emit sessionEnded(false);
                    return;
                }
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
    gripperPath_.clear();
    QDir().mkpath(QFileInfo(plan.database).absolutePath());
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

QString MainWindow::statusText() const { return stats_->text(); }

void MainWindow::showStatus(const QString& text) {
    // One line: an exception's text with newlines would make the status bar taller.
    QString line = text.simplified();
    stats_->setText(line);
    stats_->setToolTip(line);
}

void MainWindow::emergencyStop() {
    rig_->emergencyStop();  // a real arm first: it is the one that can hurt
    engine_->requestStop();  // never waits: the session stops the simulated arm between two frames
    if (refineCancel_) *refineCancel_ = true;
    experiments_->cancel();
    setBusy(false);
    showStatus(tr("Emergency stop: engine and arm stopped"));
    emergencyStopped_ = true;  // frames the engine had in hand no longer write the status bar
    log(tr("EMERGENCY STOP: engine and arm stopped"));
}

void MainWindow::runExperiment(const QString& name, int objects, const QString& jsonOut, const QStringList& extraArgs) {
    if (engine_->running() || experiments_->running()) {
        lastMessage_ = tr("Stop what is running before starting an experiment");
        log(lastMessage_), showStatus(lastMessage_);
        emit sessionEnded(false);
        return;
    }
    QDir().mkpath(QFileInfo(jsonOut).absolutePath());
    setBusy(true);
    pause_->setEnabled(false);
    progress_->setRange(0, 0);
    progress_->setFormat(tr("starting"));
    log(tr("experiment %1 with %2 objects started (Stop cancels it)").arg(name).arg(objects));
    // The experiment runs with the parameters as the window has them: every one changed is passed on.
    QStringList args{"--objects", QString::number(objects)};
    for (const auto& p : settings_.registry().list())
        if (std::string v = settings_.registry().get(p.name); v != p.defaultValue)
            args << "--set" << QString::fromStdString(p.name + "=" + v);
    args << extraArgs;
    experiments_->start(heftExecutable_, name, args, jsonOut);
}

// Labelling and comparison want room: their dock takes half the window when shown from the menu.
void MainWindow::showLabelling() {
    labellingDock_->show(), labellingDock_->raise();
    resizeDocks({labellingDock_}, {width() / 2}, Qt::Horizontal);
}

void MainWindow::showRgbd() {
    auto* dock = findChild<QDockWidget*>("dockRgbd");
    dock->show(), dock->raise();
}

void MainWindow::showComparison() {
    compare_->suggestInputs(database_->text(), labelling_->testSetPath());
    compareDock_->show(), compareDock_->raise();
    resizeDocks({compareDock_}, {width() / 2}, Qt::Horizontal);
}

void MainWindow::onFrameAvailable() {
    LiveFramePtr f = engine_->take();
    if (!f) return;
    lastFrame_ = f;
    view_->showFrame(f);
    rig_->showFrame(*f);
    if (!f->session.isEmpty()) {
        progress_->setFormat(tr("%v / %m snapshots"));
        if (f->plannedSnapshots > 0) progress_->setMaximum(f->plannedSnapshots);  // more at the camera's rate
        progress_->setValue(std::min(f->snapshots, progress_->maximum()));
        counts_->setText(tr("%1: %2 object, %3 arm, %4 rejected features so far")
                             .arg(f->session).arg(f->objectFeatures).arg(f->armFeatures).arg(f->rejectedFeatures));
        if (gripperPath_.size() < 5000) gripperPath_.push_back(f->gripperCamera_m);
    }
    updateScene3D(*f);
    if (emergencyStopped_) return;
    if (!f->recognitionNote.isEmpty()) {
        showStatus(tr("recognition off: %1").arg(f->recognitionNote));
        return;
    }
    // Per-stage timings of the engine for this frame, the rate the GUI receives, what drawing costs.
    QString stages = tr("SIFT %1 ms, matching %2 ms").arg(f->siftMs, 0, 'f', 0).arg(f->matchMs, 0, 'f', 1);
    if (!f->session.isEmpty())
        stages += tr(", tracking %1 ms, snapshot %2 ms, total %3 ms; %4 processed, %5 dropped")
                      .arg(f->trackMs, 0, 'f', 1).arg(f->snapshotMs, 0, 'f', 1).arg(f->totalMs, 0, 'f', 0)
                      .arg(counted(f->processedFrames, tr("frame"), tr("frames"))).arg(f->droppedFrames);
    showStatus(tr("frame %1  t=%2 s   SIFT %3 / %4   stereo features %5   %6   %7 fps, view drawn in %8 ms")
                        .arg(f->index)
                        .arg(f->time_s, 0, 'f', 2)
                        .arg(f->leftSift)
                        .arg(f->rightSift)
                        .arg(f->stereoFeatures)
                        .arg(stages)
                        .arg(rig_->measuredFps(), 0, 'f', 1)
                        .arg(view_->lastPaintMs(), 0, 'f', 1) +
                    (f->detections.isEmpty() ? QString() : tr("   recognised: %1").arg(f->detections.front().object)));
}

void MainWindow::updateScene3D(const LiveFrame& f) {
    if (!modelShown_) cloud_->setScene(sceneOf(f, gripperPath_));  // an object's model stays until the next start
}

void MainWindow::showLiveScene() {
    if (!modelShown_) return;
    // Back from an object's model: the live scene's camera, colours and legend.
    modelShown_ = false;
    cloud_->resetView();
    legend3d_->setText(liveLegend());
    pickInfo_->setText(tr("Click a point to see its feature; drag to rotate, wheel to zoom"));
}

QString MainWindow::liveLegend() const {
    auto swatch = [](int label, const QString& what) {
        return QString("<span style='color:%1'>&#9632;</span> %2").arg(labelColour(label).name(), what);
    };
    return tr("Preview: stereo features by depth (red near, blue far). Teaching: trajectory heads by label, "
              "%1, %2, %3, %4; white: the snapshot's features; yellow: the gripper's path. Blue box: the "
              "workspace; grey: the cameras; axes at the left camera, 10 cm: x red, y green, z blue (forward).")
        .arg(swatch(1, tr("object")), swatch(0, tr("arm")), swatch(2, tr("rejected")), swatch(-1, tr("not in a snapshot yet")));
}

QString MainWindow::describePoint(int index) const {
    if (!lastFrame_ || index < 0) return {};
    const LiveFrame& f = *lastFrame_;
    auto xyz = [](const QVector3D& p) {
        return QString("(%1, %2, %3) m").arg(p.x(), 0, 'f', 3).arg(p.y(), 0, 'f', 3).arg(p.z(), 0, 'f', 3);
    };
    if (f.session.isEmpty()) {
        if (index >= f.features.size()) return {};
        const auto& p = f.features[index];
        return tr("stereo feature at (%1, %2) px, disparity %3 px, 3D %4")
            .arg(p.left.x(), 0, 'f', 1).arg(p.left.y(), 0, 'f', 1).arg(p.left.x() - p.right.x(), 0, 'f', 1)
            .arg(xyz(p.position_m));
    }
    if (index < f.tracks.size()) {
        const auto& t = f.tracks[index];
        return tr("trajectory %1 (%2 features) at %3; %4")
            .arg(t.id).arg(t.length).arg(xyz(t.head_m))
            .arg(t.why.isEmpty() ? tr("not in a snapshot yet") : t.why);
    }
    index -= int(f.tracks.size());
    if (index < f.snapshot.size())
        return tr("snapshot feature at %1, labelled %2").arg(xyz(f.snapshot[index].position_m))
            .arg(QString(featureLabelName(FeatureLabel(f.snapshot[index].label))));
    return {};
}

}  // namespace heft::ui
