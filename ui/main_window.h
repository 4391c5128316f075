#pragma once
// The Heft window: for now the live stereo view of the simulated rig with its statistics.
#include <QMainWindow>

#include <memory>

class QAction;
class QLabel;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class LiveEngine;
class StereoView;
class PointCloudView;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(const hw::Settings& settings, QWidget* parent = nullptr);
    ~MainWindow() override;
    StereoView* stereoView() const { return view_; }
    PointCloudView* cloudView() const { return cloud_; }
    LiveEngine* engine() const { return engine_; }

public slots:
    void start();
    void stop();

private:
    void onFrameAvailable();
    StereoView* view_ = nullptr;
    PointCloudView* cloud_ = nullptr;
    LiveEngine* engine_ = nullptr;
    QLabel* stats_ = nullptr;
    QAction* startAction_ = nullptr;
    QAction* stopAction_ = nullptr;
};

}  // namespace heft::ui
