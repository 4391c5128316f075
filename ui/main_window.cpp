// The window: the stereo view, the docks around it, the controllers wired to its busy state,
// log and status bar (ui/main_window.h).
#include "ui/main_window.h"

#include "hw/settings.h"
#include "ui/compare_panel.h"
#include "ui/counted.h"
#include "ui/database_controller.h"
#include "ui/emergency_stop.h"
#include "ui/experiments_controller.h"
#include "ui/hand_eye_dialog.h"
#include "ui/labelling_panel.h"
#include "ui/live_engine.h"
#include "ui/point_cloud_view.h"
#include "ui/rgbd_panel.h"
#include "ui/rig_panel.h"
#include "ui/scene_panel.h"
#include "ui/settings_panel.h"
#include "ui/snapshot_review.h"
#include "ui/stereo_view.h"
#include "ui/teaching_controller.h"

#include <QAction>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>

#include <algorithm>

namespace heft::ui {

MainWindow::MainWindow(hw::Settings& settings, QWidget* parent) : QMainWindow(parent), settings_(settings) {
    setWindowTitle(tr("Heft"));
    panels_.view = new StereoView(this);
    setCentralWidget(panels_.view);
    // Tabs above the docks: a panel's own buttons at its foot are never mistaken for, or hidden by, the tab bar.
    setTabPosition(Qt::AllDockWidgetAreas, QTabWidget::North);
    engine_ = new LiveEngine(settings, this);
    // In this order: a later part connects to what an earlier one made.
    buildDocks();
    connectControllers();
    connectRigPanel();
    buildSessionToolBar();
    database_->addFileMenu(menuBar());
    buildViewMenu();
    buildToolsMenu();
    connectExperiments();
    connectRefinement();
    buildHelpMenu();
    connectEngine();
    database_->refresh();
    QSettings saved;
    restoredLayout_ = restoreGeometry(saved.value("window/geometry").toByteArray());
    if (!restoreState(saved.value("window/state").toByteArray())) showFirstDocks();
    if (auto* session = findChild<QToolBar*>("sessionToolBar")) session->show();
}

MainWindow::~MainWindow() { engine_->stop(); }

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

// The docks around the stereo view: 3D view, review, teaching, camera and arm, settings, log.
void MainWindow::buildDocks() {
    panels_.scene = new ScenePanel(this);
    addDock(tr("3D view"), "dock3d", panels_.scene, Qt::RightDockWidgetArea);
    panels_.review = new SnapshotReview(this);
    panels_.reviewDock = addDock(tr("Review"), "dockReview", panels_.review, Qt::RightDockWidgetArea);
    connect(panels_.review, &SnapshotReview::saved, this, [this](const QString& m) {
        lastMessage_ = m;
        log(m);
        database_->refresh();
    });
    panels_.rig = new RigPanel(settings_, this);
    database_ = new DatabaseController(this);
    teaching_ = new TeachingController(settings_, engine_, panels_.rig, database_, this);
    addDock(tr("Teaching"), "dockTeaching", teaching_->makePanel(), Qt::LeftDockWidgetArea);
    auto* rigDock = addDock(tr("Camera and arm"), "dockRig", panels_.rig, Qt::LeftDockWidgetArea);
    panels_.settings = new SettingsPanel(settings_, this);
    auto* settingsDock = addDock(tr("Settings"), "dockSettings", panels_.settings, Qt::RightDockWidgetArea);
    panels_.log = new QPlainTextEdit(this);
    panels_.log->setReadOnly(true);
    panels_.log->setMaximumBlockCount(2000);
    auto* logDock = addDock(tr("Log"), "dockLog", panels_.log, Qt::BottomDockWidgetArea);
    resizeDocks({logDock}, {110}, Qt::Vertical);  // the stereo view gets the height (until the layout is restored)
    tabifyDockWidget(rigDock, findChild<QDockWidget*>("dockTeaching"));
    tabifyDockWidget(settingsDock, findChild<QDockWidget*>("dock3d"));
    tabifyDockWidget(findChild<QDockWidget*>("dock3d"), panels_.reviewDock);
    buildModeDocks();
}

// Labelling, comparison and RGB-D: modes of the window, as docks (Tools menu).
void MainWindow::buildModeDocks() {
    panels_.labelling = new LabellingPanel(this);
    panels_.labellingDock = addDock(tr("Labelling"), "dockLabelling", panels_.labelling, Qt::RightDockWidgetArea);
    panels_.compare = new ComparePanel(settings_, this);
    panels_.compareDock = addDock(tr("Compare"), "dockCompare", panels_.compare, Qt::RightDockWidgetArea);
    panels_.rgbd = new RgbdPanel(settings_, this);
    auto* rgbdDock = addDock(tr("RGB-D"), "dockRgbd", panels_.rgbd, Qt::RightDockWidgetArea);
    tabifyDockWidget(panels_.reviewDock, panels_.labellingDock);
    tabifyDockWidget(panels_.labellingDock, panels_.compareDock);
    tabifyDockWidget(panels_.compareDock, rgbdDock);
    panels_.rgbd->setDatabase(database_->path());
    connect(database_, &DatabaseController::pathChanged, panels_.rgbd, &RgbdPanel::setDatabase);
    connect(panels_.rgbd, &RgbdPanel::messageChanged, this, [this](const QString& m) { log(m), showStatus(m); });
    connect(panels_.rgbd, &RgbdPanel::objectsLearned, database_, &DatabaseController::refresh);
    connect(panels_.labelling, &LabellingPanel::messageChanged, this, [this](const QString& m) { log(m), showStatus(m); });
    connect(panels_.compare, &ComparePanel::finished, this, [this](bool ok, const QString& m) {
        lastMessage_ = m;
        log(ok ? tr("comparison: %1").arg(m) : tr("comparison refused: %1").arg(m));
    });
}

// The teaching and database controllers: their sessions, edits and messages.
void MainWindow::connectControllers() {
    connect(teaching_, &TeachingController::starting, this, [this](const QString& line) {
        emergencyStopped_ = false;
        panels_.settings->setEnabled(false);  // the engine reads the parameters while it runs
        log(line);
        gripperPath_.clear();
        setBusy(true);
    });
    connect(teaching_, &TeachingController::refused, this, &MainWindow::refuse);
    connect(teaching_, &TeachingController::failed, this, [this](const QString& why) {
        lastMessage_ = why;
        log(why), showStatus(why);
    });
    connect(teaching_, &TeachingController::logged, this, &MainWindow::log);
    connect(teaching_, &TeachingController::refineRequested, this, [this] { refineObjects(); });
    connect(database_, &DatabaseController::said, this, [this](const QString& line) {
        log(line), showStatus(line);  // the status bar says what was done last, not an older stop
        emergencyStopped_ = false;
    });
    connect(database_, &DatabaseController::failed, this, [this](const QString& why) {
        lastMessage_ = why;
        log(why), showStatus(why);
    });
    connect(database_, &DatabaseController::logged, this, &MainWindow::log);
    connect(database_, &DatabaseController::listed, this, [this](const QStringList& objects, const QString& path) {
        panels_.labelling->setKnownObjects(objects);
        panels_.labelling->setTeachingDatabase(path);
    });
    DatabaseController::Actions actions;
    actions.review = [this](const QString& object) { return reviewObject(object); };
    actions.showModel = [this](const QString& object) { return showObjectModel(object); };
    actions.resume = [this](const QString& object, bool incomplete) { return teaching_->resume(object, incomplete); };
    actions.mayEdit = [this] { return !engine_->running(); };
    database_->setActions(actions);
}

bool MainWindow::reviewObject(const QString& object) {
    if (!panels_.review->load(database_->path(), object)) {
        lastMessage_ = panels_.review->message();
        log(lastMessage_), showStatus(lastMessage_);
        return false;
    }
    panels_.reviewDock->show(), panels_.reviewDock->raise();
    log(panels_.review->message());
    return true;
}

bool MainWindow::showObjectModel(const QString& object) {
    try {
        const QString summary = panels_.scene->showModel(database_->path(), object, settings_.recog);
        if (auto* dock = findChild<QDockWidget*>("dock3d")) dock->show(), dock->raise();
        log(summary), showStatus(summary);
        return true;
    } catch (const std::exception& e) {
        lastMessage_ = QString::fromStdString(e.what());
        log(lastMessage_), showStatus(lastMessage_);
        return false;
    }
}

void MainWindow::connectRigPanel() {
    RigPanel* rig = panels_.rig;
    connect(rig, &RigPanel::startRequested, this, &MainWindow::start);
    connect(rig, &RigPanel::stopRequested, this, &MainWindow::stop);
    connect(rig, &RigPanel::sourceChanged, this, [this](const QString& spec, const QString& calib) {
        engine_->setSource(spec, calib);
        log(tr("source for the next start: %1").arg(spec));
    });
    connect(rig, &RigPanel::recordingRequested, this, [this](const QString& dir) {
        engine_->setRecording(dir);
        log(dir.isEmpty() ? tr("recording stopped") : tr("recording into %1").arg(dir));
    });
    connect(rig, &RigPanel::cameraControlsChanged, this, [this](double exposure, double gain) { engine_->setCameraControls(exposure, gain); });
    connect(rig, &RigPanel::armMessage, this, &MainWindow::log);
    connect(rig, &RigPanel::pauseRequested, this, &MainWindow::setPaused);
    connect(rig, &RigPanel::calibrationChanged, this, [this](const QString& m) {
        lastMessage_ = m;
        log(m), showStatus(m);
    });
    connect(panels_.settings, &SettingsPanel::refused, this, [this](const QString& m) { log(m), showStatus(m); });
    connect(panels_.settings, &SettingsPanel::changed, teaching_, &TeachingController::showParameters);
    connect(rig, &RigPanel::sourceChanged, teaching_, &TeachingController::showParameters);
    teaching_->showParameters();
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
    connect(matches, &QAction::toggled, panels_.view, &StereoView::setShowMatches);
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
        database_->refresh();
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
        if (panels_.review->load(database_->path(), object)) {
            panels_.reviewDock->show(), panels_.reviewDock->raise();
            log(tr("review the %1 snapshots of '%2' (Snapshot review), then Save review").arg(panels_.review->snapshotCount()).arg(object));
        } else {
            log(panels_.review->message());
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
        teaching_->showParameters();  // the Teaching panel's motion, held object and plan show it
        return true;
    } catch (const std::exception& e) {
        lastMessage_ = QString::fromStdString(e.what());
        log(lastMessage_);
        return false;
    }
}

void MainWindow::refuse(const QString& why) {
    lastMessage_ = why;
    log(why), showStatus(why);
    emit sessionEnded(false);
}

void MainWindow::log(const QString& line) {
    panels_.log->appendPlainText(QDateTime::currentDateTime().toString("hh:mm:ss  ") + line);
}

void MainWindow::closeEvent(QCloseEvent* e) {
    // No question while the arm moves (a dialog would hold the window, and the arm would go on
    // behind it): closing stops first, as the emergency stop does; what was stored is kept and
    // the session marked incomplete (Resume goes on with it).
    if (engine_->running()) emergencyStop();
    engine_->stop();
    experiments_->cancel(), refinement_->cancel();  // an experiment stops at its next frame or step
    QSettings saved;
    saved.setValue("window/geometry", saveGeometry());
    saved.setValue("window/state", saveState());
    e->accept();
}

void MainWindow::start() {
    emergencyStopped_ = false;
    panels_.scene->showLive();
    engine_->setHandEye(panels_.rig->handEyeFile());
    engine_->start(recognize_->isChecked() ? database_->path() : QString());
    startAction_->setEnabled(false);
    stopAction_->setEnabled(true);
    pause_->setEnabled(true);
    panels_.rig->setRunning(true, false);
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
    panels_.rig->setRunning(false, false);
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
    panels_.rig->setRunning(engine_->running(), paused);
    log(paused ? tr("paused: the session and the arm hold") : tr("resumed"));
}

void MainWindow::setBusy(bool busy) {
    if (!busy && panels_.settings) panels_.settings->setEnabled(true);
    busy_ = busy;
    emergency_->setArmed(busy);
    teaching_->setBusy(busy);
    startAction_->setEnabled(!busy);
    stopAction_->setEnabled(busy);
    pause_->setEnabled(busy);
    panels_.rig->setRunning(busy, false);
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
    panels_.rig->emergencyStop();  // a real arm first: it is the one that can hurt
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
    panels_.labellingDock->show(), panels_.labellingDock->raise();
    resizeDocks({panels_.labellingDock}, {width() / 2}, Qt::Horizontal);
}

void MainWindow::showRgbd() {
    auto* dock = findChild<QDockWidget*>("dockRgbd");
    dock->show(), dock->raise();
}

void MainWindow::showComparison() {
    panels_.compare->suggestInputs(database_->path(), panels_.labelling->testSetPath());
    panels_.compareDock->show(), panels_.compareDock->raise();
    resizeDocks({panels_.compareDock}, {width() / 2}, Qt::Horizontal);
}

void MainWindow::onFrameAvailable() {
    LiveFramePtr f = engine_->take();
    if (!f) return;
    panels_.view->showFrame(f);
    panels_.rig->showFrame(*f);
    if (!f->session.isEmpty()) {
        QProgressBar* progress = teaching_->progressBar();
        progress->setFormat(tr("%v / %m snapshots"));
        if (f->plannedSnapshots > 0) progress->setMaximum(f->plannedSnapshots);  // more at the camera's rate
        progress->setValue(std::min(f->snapshots, progress->maximum()));
        teaching_->countsLabel()->setText(tr("%1: %2 object, %3 arm, %4 rejected features so far")
                                              .arg(f->session).arg(f->objectFeatures).arg(f->armFeatures).arg(f->rejectedFeatures));
        if (gripperPath_.size() < 5000) gripperPath_.push_back(f->gripperCamera_m);
    }
    panels_.scene->showFrame(f, gripperPath_);
    if (emergencyStopped_) return;
    showFrameStatus(*f);
}

// Per-stage timings of the engine for this frame, the rate the GUI receives, what drawing costs.
void MainWindow::showFrameStatus(const LiveFrame& frame) {
    const LiveFrame* f = &frame;
    if (!f->recognitionNote.isEmpty()) {
        showStatus(tr("recognition off: %1").arg(f->recognitionNote));
        return;
    }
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
                        .arg(panels_.rig->measuredFps(), 0, 'f', 1)
                        .arg(panels_.view->lastPaintMs(), 0, 'f', 1) +
                    (f->detections.isEmpty() ? QString() : tr("   recognised: %1").arg(f->detections.front().object)) +
                    (f->detections.isEmpty() || !f->detections.front().inBase
                         ? QString()
                         : tr(" at (%1, %2, %3) m in the arm's base frame")
                               .arg(f->detections.front().positionBase_m.x(), 0, 'f', 3)
                               .arg(f->detections.front().positionBase_m.y(), 0, 'f', 3)
                               .arg(f->detections.front().positionBase_m.z(), 0, 'f', 3)));
}


}  // namespace heft::ui
