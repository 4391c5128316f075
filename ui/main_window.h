#pragma once
// The Heft window: the live stereo view in the middle, docks around it, and the controllers that
// hold the state and the actions (teaching, the database, refinement, experiments); the window
// builds the docks and menus and wires the controllers to its busy state, log and status bar.
#include "ui/experiment_runner.h"
#include "ui/refine_controller.h"
#include "ui/window_panels.h"

#include <QMainWindow>
#include <QPointer>
#include <QVector3D>

#include <memory>
#include <vector>

class QAction;
class QLabel;
class QTextDocument;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class DatabaseController;
class EmergencyStop;
class ExperimentsController;
class HandEyeDialog;
class LiveEngine;
class TeachingController;
struct LiveFrame;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(hw::Settings& settings, QWidget* parent = nullptr);
    ~MainWindow() override;
    const WindowPanels& panels() const { return panels_; }
    LiveEngine* engine() const { return engine_; }
    QAction* recognizeAction() const { return recognize_; }
    QAction* pauseAction() const { return pause_; }
    TeachingController* teaching() const { return teaching_; }
    DatabaseController* database() const { return database_; }
    ExperimentsController* experiments() const { return experiments_; }
    RefineController* refinement() const { return refinement_; }
    QLabel* statusLabel() const { return stats_; }
    QString statusText() const;
    const QString& lastSessionMessage() const { return lastMessage_; }
    bool setParameter(const QString& assignment);  // "name=value"; false (and lastSessionMessage) when refused
    void showLabelling();
    void showComparison();
    void showRgbd();
    // An experiment of the Experiments menu with these options; the result JSON goes to jsonOut.
    void runExperiment(const ExperimentOptions& options, const QString& jsonOut);
    void refineObjects(RefineController::Confirmation confirmation = RefineController::Confirmation::Ask);
    void setAboutText(const QString& text) { aboutText_ = text; }  // Help > About: `heft --version`'s report
    bool restoredLayout() const { return restoredLayout_; }     // the last run's geometry was restored
    static void fitImagesToWidth(QTextDocument& document, int width_px);

public slots:
    void start();
    void stop();
    void emergencyStop();
    void setPaused(bool paused);
    void showOperatorGuide();
    // Tools > Hand-eye calibration (nullptr, with the reason in the log, while a session runs).
    HandEyeDialog* showHandEyeCalibration();

signals:
    void sessionEnded(bool ok);  // a session, an experiment, a refinement or a refusal ended

protected:
    void closeEvent(QCloseEvent* e) override;
    void showEvent(QShowEvent* e) override;

private:
    void log(const QString& line);
    void showStatus(const QString& text);
    void refuse(const QString& why);  // the last message, the log, the status bar; the session ended not done
    void setBusy(bool busy);
    void showPaused(bool paused);
    class QDockWidget* addDock(const QString& title, const char* name, QWidget* w, Qt::DockWidgetArea area);
    void buildDocks();
    void buildModeDocks();
    void showFirstDocks();
    void connectRigPanel();
    void connectControllers();
    void connectRefinement();
    void connectExperiments();
    void connectEngine();
    void buildSessionToolBar();
    void buildHelpMenu();
    void buildViewMenu();
    void buildToolsMenu();
    void onFrameAvailable();
    void showFrameStatus(const LiveFrame& f);
    bool reviewObject(const QString& object);
    bool showObjectModel(const QString& object);
    hw::Settings& settings_;
    WindowPanels panels_;
    LiveEngine* engine_ = nullptr;
    TeachingController* teaching_ = nullptr;
    DatabaseController* database_ = nullptr;
    ExperimentsController* experiments_ = nullptr;
    RefineController* refinement_ = nullptr;
    QPointer<HandEyeDialog> handEye_;
    EmergencyStop* emergency_ = nullptr;
    QAction *startAction_ = nullptr, *stopAction_ = nullptr, *pause_ = nullptr, *recognize_ = nullptr;
    QLabel* stats_ = nullptr;
    std::vector<QVector3D> gripperPath_;  // this session's, left camera frame
    QString lastMessage_, aboutText_;
    bool busy_ = false, restoredLayout_ = false, sizeDocksOnShow_ = false, emergencyStopped_ = false;
};

}  // namespace heft::ui
