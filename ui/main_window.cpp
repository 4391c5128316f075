#include "ui/main_window.h"
#include "ui/compact_form.h"
#include "ui/emergency_stop.h"
#include "ui/hand_eye_dialog.h"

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
#include "ui/experiments_controller.h"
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
    connectExperiments();
    connectRefinement();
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
    engine_->setHandEye(rig_->handEyeFile());
    engine_->start(recognize_->isChecked() ? database_->text() : QString());
    startAction_->setEnabled(false);
    stopAction_->setEnabled(true);
    pause_->setEnabled(true);
    rig_->setRunning(true, false);
}

void MainWindow::stop() {
    engine_->stop();
    refinement_->cancel();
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


QString MainWindow::statusText() const { return stats_->text(); }

void MainWindow::showStatus(const QString& text) {
    // One line: an exception's text with newlines would make the status bar taller.
    QString line = text.simplified();
    stats_->setText(line);
    stats_->setToolTip(line);
}

void MainWindow::emergencyStop() {
    rig_->emergencyStop();  // a real arm first: it is the one that can hurt
    if (handEye_) handEye_->stop();
    engine_->requestStop();  // never waits: the session stops the simulated arm between two frames
    refinement_->cancel();
    experiments_->cancel();
    setBusy(false);
    showStatus(tr("Emergency stop: engine and arm stopped"));
    emergencyStopped_ = true;  // frames the engine had in hand no longer write the status bar
    log(tr("EMERGENCY STOP: engine and arm stopped"));
}

void MainWindow::runExperiment(const ExperimentOptions& options, const QString& jsonOut) { experiments_->run(options, jsonOut); }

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
                    (f->detections.isEmpty() ? QString() : tr("   recognised: %1").arg(f->detections.front().object)) +
                    (f->detections.isEmpty() || !f->detections.front().inBase
                         ? QString()
                         : tr(" at (%1, %2, %3) m in the arm's base frame")
                               .arg(f->detections.front().positionBase_m.x(), 0, 'f', 3)
                               .arg(f->detections.front().positionBase_m.y(), 0, 'f', 3)
                               .arg(f->detections.front().positionBase_m.z(), 0, 'f', 3)));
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
