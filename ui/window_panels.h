#pragma once
// The window's parts: the stereo view in the middle and the panels of its docks, as the window
// builds them (MainWindow::panels(); tests and scripts reach a panel through it).
class QDockWidget;
class QPlainTextEdit;

namespace heft::ui {

class ComparePanel;
class LabellingPanel;
class RgbdPanel;
class RigPanel;
class ScenePanel;
class SettingsPanel;
class SnapshotReview;
class StereoView;

struct WindowPanels {
    StereoView* view = nullptr;         // the live stereo view
    ScenePanel* scene = nullptr;        // the 3D view
    SnapshotReview* review = nullptr;
    LabellingPanel* labelling = nullptr;
    ComparePanel* compare = nullptr;
    RigPanel* rig = nullptr;            // the camera and the arm
    RgbdPanel* rgbd = nullptr;
    SettingsPanel* settings = nullptr;
    QPlainTextEdit* log = nullptr;
    QDockWidget *reviewDock = nullptr, *labellingDock = nullptr, *compareDock = nullptr;
};

}  // namespace heft::ui
