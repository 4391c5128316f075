#include "ui/main_window.h"

#include "ui/live_engine.h"
#include "ui/point_cloud_view.h"
#include "ui/stereo_view.h"

#include <QAction>
#include <QDockWidget>
#include <QLabel>
#include <QMessageBox>
#include <QStatusBar>
#include <QToolBar>

#include <algorithm>

namespace heft::ui {

MainWindow::MainWindow(const hw::Settings& settings, QWidget* parent) : QMainWindow(parent) {
    setWindowTitle(tr("Heft"));
    view_ = new StereoView(this);
    setCentralWidget(view_);
    engine_ = new LiveEngine(settings, this);
    cloud_ = new PointCloudView(this);
    auto* dock = new QDockWidget(tr("3D view"), this);
    dock->setObjectName("dock3d");
    dock->setWidget(cloud_);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    auto* bar = addToolBar(tr("Session"));
    startAction_ = bar->addAction(tr("Start"), this, &MainWindow::start);
    stopAction_ = bar->addAction(tr("Stop"), this, &MainWindow::stop);
    auto* matches = bar->addAction(tr("Show correspondences"));
    matches->setCheckable(true);
    matches->setChecked(true);
    connect(matches, &QAction::toggled, view_, &StereoView::setShowMatches);
    stopAction_->setEnabled(false);
    stats_ = new QLabel(tr("Simulated rig ready"), this);
    statusBar()->addWidget(stats_, 1);
    connect(engine_, &LiveEngine::frameAvailable, this, &MainWindow::onFrameAvailable, Qt::QueuedConnection);
    connect(engine_, &LiveEngine::failed, this, [this](const QString& msg) {
        stop();
        QMessageBox::critical(this, tr("Heft"), msg);
    }, Qt::QueuedConnection);
}

MainWindow::~MainWindow() { engine_->stop(); }

void MainWindow::start() {
    engine_->start();
    startAction_->setEnabled(false);
    stopAction_->setEnabled(true);
}

void MainWindow::stop() {
    engine_->stop();
    startAction_->setEnabled(true);
    stopAction_->setEnabled(false);
}

void MainWindow::onFrameAvailable() {
    LiveFramePtr f = engine_->take();
    if (!f) return;
    view_->showFrame(f);
    // Stereo features in 3D, coloured from near (warm) to far (cold).
    Scene3D scene;
    for (const auto& feature : f->features) {
        float t = std::clamp((feature.depth_m - 0.4f) / 1.6f, 0.f, 1.f);
        scene.points.push_back({feature.position_m, QColor::fromHsvF(0.66f * t, 0.8f, 1.0f)});
    }
    cloud_->setScene(scene);
    stats_->setText(tr("frame %1  t=%2 s   SIFT %3 / %4   stereo features %5   SIFT %6 ms, matching %7 ms")
                        .arg(f->index)
                        .arg(f->time_s, 0, 'f', 2)
                        .arg(f->leftSift)
                        .arg(f->rightSift)
                        .arg(f->features.size())
                        .arg(f->siftMs, 0, 'f', 0)
                        .arg(f->matchMs, 0, 'f', 1));
}

}  // namespace heft::ui
