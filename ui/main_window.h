#pragma once
// The Heft window: for now the live stereo view of the simulated rig with its statistics.
#include "hw/sim/sim_params.h"
#include "ui/experiment_runner.h"
#include "ui/refine_controller.h"

#include <QMainWindow>
#include <QPointer>
#include <QStringList>
#include <QVector3D>

#include <atomic>
#include <vector>

#include <functional>
#include <memory>
#include <optional>
#include <string>

class QAction;
class QCheckBox;
class QComboBox;
class QDockWidget;
class QLabel;
class QLineEdit;
class QListWidget;
class QMenu;
class QMessageBox;
class QShortcut;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTextDocument;
class QFormLayout;
class QVBoxLayout;

namespace heft::hw { struct Settings; }
namespace heft::db { class ObjectDatabase; struct RefinementPlan; }

namespace heft::ui {

class LiveEngine;
class StereoView;
class PointCloudView;
class RigPanel;
class SettingsPanel;
class SnapshotReview;
class ExperimentsController;
class LabellingPanel;
class ComparePanel;
class HandEyeDialog;
struct LiveFrame;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(hw::Settings& settings, QWidget* parent = nullptr);
    ~MainWindow() override;
    StereoView* stereoView() const { return view_; }
    PointCloudView* cloudView() const { return cloud_; }
    RigPanel* rigPanel() const { return rig_; }
    class RgbdPanel* rgbdPanel() const { return rgbd_; }
    SettingsPanel* settingsPanel() const { return settingsPanel_; }
    QPlainTextEdit* logView() const { return log_; }
    LiveEngine* engine() const { return engine_; }
    QAction* recognizeAction() const { return recognize_; }
    QAction* pauseAction() const { return pause_; }
    SnapshotReview* snapshotReview() const { return review_; }
    LabellingPanel* labellingPanel() const { return labelling_; }
    ComparePanel* comparePanel() const { return compare_; }
    // The Experiments menu: its runner, the aspects plot.
    ExperimentsController* experiments() const { return experiments_; }
    // Shows and raises the labelling or comparison mode.
    void showLabelling();
    void showComparison();
    void showRgbd();
    QLabel* pickLabel() const { return pickInfo_; }
    // What the arm holds for the next session: the simulator's sim.object, or the real gripper's.
    QLabel* heldObjectLabel() const { return held_; }
    QLabel* statusLabel() const { return stats_; }

    // The teaching controls (for tests and scripting).
    QLineEdit* databaseEdit() const { return database_; }
    QLineEdit* objectEdit() const { return object_; }
    QSpinBox* snapshotsSpin() const { return snapshots_; }
    QListWidget* objectList() const { return objects_; }
    const QString& lastSessionMessage() const { return lastMessage_; }
    QString statusText() const;
    // "name=value" into the parameter registry; false (and lastSessionMessage) when refused.
    bool setParameter(const QString& assignment);

public slots:
    void start();
    void stop();
    void trainArm();
    void teachObject();
    void emergencyStop();
    void refreshDatabase();
    // Makes `path` the window's database (the next sessions' and the list's), first among the recent ones.
    void openDatabase(const QString& path);
    void showOperatorGuide();
    // Tools > Hand-eye calibration, filled in from the camera and arm panels (nullptr, with the
    // reason in the log, while a session runs). The window's emergency stop stops its arm too.
    HandEyeDialog* showHandEyeCalibration();
    static void fitImagesToWidth(QTextDocument& document, int width_px);
    // What Help > About shows under the name: `heft --version`'s report.
    void setAboutText(const QString& text) { aboutText_ = text; }
    bool restoredLayout() const { return restoredLayout_; }  // the last run's geometry was restored
    // The selected object of the database list, renamed or deleted (after the operator confirms).
    bool renameSelected(const QString& to);
    bool deleteSelected();
    // Shows the selected object's all-aspect model in the 3D view (its own frame).
    bool showSelectedModel();
    // Opens the selected object's snapshots in the review panel.
    bool reviewSelected();
    // Teaches more snapshots into the selected incomplete object (heft teach --resume).
    bool resumeSelected();
    void setPaused(bool paused);
    // An experiment of the Experiments menu (Tables 1-3, Figure 8, aspects) with these options,
    // unless a session runs; the result JSON goes to jsonOut. sessionEnded reports it; Stop cancels it.
    void runExperiment(const ExperimentOptions& options, const QString& jsonOut);
    QProgressBar* progressBar() const { return progress_; }
    // What is known about point `index` of the 3D view's scene (the last frame shown).
    QString describePoint(int index) const;
    // Cross-object refinement of the window's database (ui/refine_controller.h); sessionEnded
    // reports it, refinement() asks and applies.
    void refineObjects(RefineController::Confirmation confirmation = RefineController::Confirmation::Ask);
    RefineController* refinement() const { return refinement_; }

signals:
    void sessionEnded(bool ok);

protected:
    void closeEvent(QCloseEvent* e) override;
    void showEvent(QShowEvent* e) override;

private:
    static constexpr int kIncompleteRole = Qt::UserRole + 1;  // on an object list item: its session was interrupted
    void onFrameAvailable();
    void log(const QString& line);
    void showStatus(const QString& text);
    QDockWidget* addDock(const QString& title, const char* name, QWidget* w, Qt::DockWidgetArea area);
    QWidget* makeTeachingPanel();
    QFormLayout* makeSessionForm(QWidget* panel);
    void addObjectList(QWidget* panel, QVBoxLayout* layout);
    void buildDocks();
    void showFirstDocks();
    void connectRigPanel();
    void buildSessionToolBar();
    void buildFileMenu();
    void fillRecentMenu();
    void buildHelpMenu();
    void buildViewMenu();
    void buildToolsMenu();
    void connectExperiments();
    void connectEngine();
    // grasp: another grasp of a taught object (SessionPlan::grasp).
    void startSession(bool armTraining, bool resume = false, std::optional<hw::sim::GraspAngles> grasp = std::nullopt);
    void updateObjectActions();
    void showPaused(bool paused);
    void setBusy(bool busy);
    // Runs an edit of the selected object in the database; its message goes to the log.
    bool editSelected(const std::function<QString(db::ObjectDatabase&, const std::string&)>& edit);
    void updateScene3D(const LiveFrame& f);
    QString liveLegend() const;  // what the 3D view's colours mean for a live frame
    QLabel* legend3d_ = nullptr;
    bool modelShown_ = false;  // the 3D view shows an object's model until the next start
    void showLiveScene();
    int plannedSnapshots() const;  // what the next session plans, before it starts
    void showPlannedSnapshots();
    StereoView* view_ = nullptr;
    SnapshotReview* review_ = nullptr;
    QDockWidget* reviewDock_ = nullptr;
    QLabel* pickInfo_ = nullptr;
    QAction* pause_ = nullptr;
    std::shared_ptr<const LiveFrame> lastFrame_;
    std::vector<QVector3D> gripperPath_;  // this session's, left camera frame
    RefineController* refinement_ = nullptr;
    void connectRefinement();
    QPointer<HandEyeDialog> handEye_;
    ExperimentsController* experiments_ = nullptr;
    LabellingPanel* labelling_ = nullptr;
    ComparePanel* compare_ = nullptr;
    QDockWidget *labellingDock_ = nullptr, *compareDock_ = nullptr;
    PointCloudView* cloud_ = nullptr;
    RigPanel* rig_ = nullptr;
    class RgbdPanel* rgbd_ = nullptr;
    SettingsPanel* settingsPanel_ = nullptr;
    QPlainTextEdit* log_ = nullptr;
    hw::Settings& settings_;
    LiveEngine* engine_ = nullptr;
    QLabel* stats_ = nullptr;
    QAction* startAction_ = nullptr;
    QAction* stopAction_ = nullptr;
    QAction* recognize_ = nullptr;
    QLineEdit *database_ = nullptr, *object_ = nullptr;
    QSpinBox* snapshots_ = nullptr;
    QCheckBox* cameraRate_ = nullptr;
    QComboBox* motion_ = nullptr;
    QPushButton *trainButton_ = nullptr, *teachButton_ = nullptr, *refineButton_ = nullptr, *resumeButton_ = nullptr;
    QLabel* held_ = nullptr;
    void showHeldObject();
    bool busy_ = false, hasArmDatabase_ = false, restoredLayout_ = false, sizeDocksOnShow_ = false, emergencyStopped_ = false;
    QProgressBar* progress_ = nullptr;
    QLabel* counts_ = nullptr;
    QListWidget* objects_ = nullptr;
    QString lastMessage_, aboutText_;
    QMenu* recentMenu_ = nullptr;
    class EmergencyStop* emergency_ = nullptr;
};

}  // namespace heft::ui
