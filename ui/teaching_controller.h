#pragma once
// The window's teaching: its panel (the database, the snapshot plan, the camera rate and the
// motion, the object in the gripper, Train, Teach and Refine, the session's progress, the object
// list of the database controller) and the sessions it starts on the engine: arm training,
// teaching, resuming an object or adding a grasp. The window wires the signals to its busy state,
// log and status bar.
#include "hw/sim/sim_params.h"

#include <QObject>
#include <QString>

#include <optional>

class QCheckBox;
class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QWidget;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class DatabaseController;
class LiveEngine;
class RigPanel;

class TeachingController : public QObject {
    Q_OBJECT
public:
    TeachingController(hw::Settings& settings, LiveEngine* engine, RigPanel* rig, DatabaseController* database, QWidget* window);
    QWidget* makePanel();
    QLineEdit* objectEdit() const { return object_; }
    QSpinBox* snapshotsSpin() const { return snapshots_; }
    QLabel* heldObjectLabel() const { return held_; }
    QProgressBar* progressBar() const { return progress_; }
    QLabel* countsLabel() const { return counts_; }
    void setBusy(bool busy);
    void showParameters();  // after a parameter changed elsewhere: the motion, the held object, the plan

public slots:
    void trainArm();
    void teachObject();
    // More snapshots into `object` (incomplete: its session was stopped), or another grasp of it.
    bool resume(const QString& object, bool incomplete);

signals:
    void starting(const QString& line);  // a session is about to start: the window goes busy
    void refused(const QString& why);    // nothing started (the window's session ends, not done)
    void failed(const QString& why);     // a resume that could not be planned
    void logged(const QString& line);
    void refineRequested();

private:
    QFormLayout* makeSessionForm(QWidget* panel);
    QComboBox* makeMotionChoice(QWidget* panel);
    void startSession(bool armTraining, bool resume = false, std::optional<hw::sim::GraspAngles> grasp = std::nullopt);
    int plannedSnapshots() const;
    void showPlannedSnapshots();
    void showHeldObject();
    hw::Settings& settings_;
    LiveEngine* engine_;
    RigPanel* rig_;
    DatabaseController* database_;
    QWidget* window_;
    QLineEdit* object_ = nullptr;
    QSpinBox* snapshots_ = nullptr;
    QCheckBox* cameraRate_ = nullptr;
    QComboBox* motion_ = nullptr;
    QLabel *held_ = nullptr, *counts_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QPushButton *train_ = nullptr, *teach_ = nullptr, *refine_ = nullptr;
    bool busy_ = false;
};

}  // namespace heft::ui
