// The window's menus: View (overlays and layouts), Tools (labelling,
// comparison), Experiments (ui/experiments_controller.h) and Help; File is the database controller's.
#include "ui/main_window.h"

#include "hw/settings.h"
#include "ui/experiments_controller.h"
#include "ui/scene_panel.h"
#include "ui/teaching_controller.h"
#include "ui/hand_eye_dialog.h"
#include "ui/rig_panel.h"
#include "ui/live_engine.h"
#include "hw/session/live_rig.h"
#include "ui/image_convert.h"
#include "ui/labelling_panel.h"
#include "ui/live_frame.h"
#include "ui/point_cloud_view.h"
#include "ui/stereo_view.h"
#include "ui/user_paths.h"

#include <QActionGroup>
#include <QApplication>
#include <QDateTime>
#include <QDialog>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QScreen>
#include <QSettings>
#include <QTextBrowser>
#include <QImage>
#include <QPixmap>
#include <QTextImageFormat>
#include <QTextDocument>
#include <QTextCursor>
#include <QTextBlock>
#include <QVBoxLayout>

#include <algorithm>

namespace heft::ui {

// The operator guide (docs/gui.md, built into the executable) and the versions.
void MainWindow::buildHelpMenu() {
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("Operator &guide"), QKeySequence::HelpContents, this, &MainWindow::showOperatorGuide);
    help->addAction(tr("&About Heft"), this, [this] {
        QMessageBox box(QMessageBox::Information, tr("About Heft"), tr("Heft: a robot learns to recognise objects by manipulating them."),
                        QMessageBox::Ok, this);
        box.setInformativeText(aboutText_.isEmpty() ? tr("Qt %1").arg(qVersion()) : aboutText_);
        if (!qEnvironmentVariableIsSet("HEFT_NO_DIALOGS")) box.exec();
    });
}

void MainWindow::showOperatorGuide() {
    QFile guide(":/docs/gui.md");
    auto* dialog = new QDialog(this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setObjectName("operatorGuide");
    dialog->setWindowTitle(tr("Heft operator guide"));
    auto* layout = new QVBoxLayout(dialog);
    auto* text = new QTextBrowser(dialog);
    text->setOpenExternalLinks(true);
    text->setSearchPaths({":/docs"});  // the guide's screenshots are built in beside it
    QRect screen = this->screen() ? this->screen()->availableGeometry() : QRect(0, 0, 1280, 800);
    dialog->resize(std::min(900, screen.width() - 40), std::min(800, screen.height() - 60));
    if (guide.open(QIODevice::ReadOnly)) {
        text->setMarkdown(QString::fromUtf8(guide.readAll()));
        fitImagesToWidth(*text->document(), dialog->width() - 60);
    } else {
        text->setPlainText(tr("The operator guide is not built into this executable (docs/gui.md)"));
    }
    layout->addWidget(text);
    dialog->show();
}

// Screenshots taken on a full-HD screen, shown no wider than the guide's page.
void MainWindow::fitImagesToWidth(QTextDocument& document, int width_px) {
    for (QTextBlock block = document.begin(); block.isValid(); block = block.next())
        for (auto it = block.begin(); !it.atEnd(); ++it) {
            const QTextFragment fragment = it.fragment();
            if (!fragment.charFormat().isImageFormat()) continue;
            QTextImageFormat image = fragment.charFormat().toImageFormat();
            const QVariant loaded = document.resource(QTextDocument::ImageResource, QUrl(image.name()));
            const QSize size = loaded.value<QImage>().isNull() ? loaded.value<QPixmap>().size() : loaded.value<QImage>().size();
            if (size.isEmpty() || size.width() <= width_px) continue;
            image.setWidth(width_px), image.setHeight(double(size.height()) * width_px / size.width());
            QTextCursor cursor(&document);
            cursor.setPosition(fragment.position());
            cursor.setPosition(fragment.position() + fragment.length(), QTextCursor::KeepAnchor);
            cursor.setCharFormat(image);
        }
}

// Overlays and layouts of the stereo view, the 3D view.
void MainWindow::buildViewMenu() {
    // Overlays of the stereo view, in the View menu.
    QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
    const std::pair<const char*, StereoView::Overlay> overlays[] = {
        {QT_TR_NOOP("Stereo features"), StereoView::Features}, {QT_TR_NOOP("Trajectory trails"), StereoView::Trails},
        {QT_TR_NOOP("Snapshot markers"), StereoView::Snapshots}, {QT_TR_NOOP("Gripper position"), StereoView::Gripper},
        {QT_TR_NOOP("Detections"), StereoView::Detections}, {QT_TR_NOOP("Workspace region"), StereoView::Workspace}};
    for (const auto& [label, overlay] : overlays) {
        QAction* a = viewMenu->addAction(tr(label));
        a->setCheckable(true);
        a->setChecked(true);
        connect(a, &QAction::toggled, panels_.view, [this, o = overlay](bool on) { panels_.view->setOverlay(o, on); });
    }
    viewMenu->addSeparator();
    auto* layouts = new QActionGroup(this);
    const std::pair<const char*, StereoView::Layout> shown[] = {{QT_TR_NOOP("Both images when the view is wide"), StereoView::Layout::Auto},
                                                                {QT_TR_NOOP("Both images"), StereoView::Layout::SideBySide},
                                                                {QT_TR_NOOP("Left image only"), StereoView::Layout::LeftOnly},
                                                                {QT_TR_NOOP("Right image only"), StereoView::Layout::RightOnly}};
    for (const auto& [label, l] : shown) {
        QAction* a = viewMenu->addAction(tr(label));
        a->setCheckable(true);
        a->setChecked(l == StereoView::Layout::Auto);
        layouts->addAction(a);
        connect(a, &QAction::triggered, panels_.view, [this, l = l] { panels_.view->setLayout(l); });
    }
    viewMenu->addAction(tr("Fit images (reset zoom)"), QKeySequence(Qt::Key_0), panels_.view, &StereoView::resetZoom);
    viewMenu->addSeparator();
    viewMenu->addAction(tr("Reset 3D view"), panels_.scene->cloud(), &PointCloudView::resetView);
    // Every panel, so that one closed with its X can be opened again (the docks are built first).
    QMenu* panels = viewMenu->addMenu(tr("Panels"));
    for (auto* dock : findChildren<QDockWidget*>()) panels->addAction(dock->toggleViewAction());
}

HandEyeDialog* MainWindow::showHandEyeCalibration() {
    if (handEye_) return handEye_;
    if (busy_ || engine_->running()) {
        log(tr("Hand-eye calibration: stop the running session first (the calibration moves the arm and reads the camera)"));
        return nullptr;
    }
    HandEyeDialogSetup setup;
    setup.arm = panels_.rig->armSpec(), setup.calibration = panels_.rig->calibrationFile();
    if (hw::isLiveCamera(panels_.rig->sourceSpec().toStdString())) setup.camera = panels_.rig->sourceSpec();
    setup.output = panels_.rig->handEyeFile().isEmpty() ? QDir(userDataDir()).filePath("hand_eye.yml") : panels_.rig->handEyeFile();
    panels_.rig->disconnectArm();  // the calibration takes control of the arm
    handEye_ = new HandEyeDialog(settings_, setup, this);
    handEye_->setAttribute(Qt::WA_DeleteOnClose);
    connect(handEye_, &HandEyeDialog::saved, this, [this](const QString& path) {
        panels_.rig->setHandEyeFile(path);
        log(tr("hand-eye file %1: live sessions with this camera and arm take it").arg(path));
    });
    connect(handEye_, &HandEyeDialog::finished, this, [this](bool ok) {
        if (handEye_) log(tr("hand-eye calibration: %1").arg(ok ? handEye_->summary() : handEye_->message()));
    });
    return handEye_;
}

void MainWindow::buildToolsMenu() {
    QMenu* toolsMenu = menuBar()->addMenu(tr("&Tools"));
    toolsMenu->addAction(tr("Label test images"), QKeySequence(tr("Ctrl+L")), this, &MainWindow::showLabelling);
    toolsMenu->addAction(tr("Compare databases"), QKeySequence(tr("Ctrl+K")), this, &MainWindow::showComparison);
    toolsMenu->addAction(tr("Hand-eye calibration..."), this, [this] {
        if (HandEyeDialog* d = showHandEyeCalibration()) d->show();
    });
    toolsMenu->addAction(tr("Grab the live frame as a test image"), this, [this] {
        const auto last = panels_.scene->lastFrame();
        if (!last || last->left.isNull()) return log(tr("no live frame yet: press Start"));
        const LiveFrame& f = *last;
        std::string calib = QString("{\"fx\": %1, \"fy\": %1, \"cx\": %2, \"cy\": %3, \"baseline_m\": %4}")
                                .arg(f.focal_px).arg((f.resolution.width() - 1) / 2.0).arg((f.resolution.height() - 1) / 2.0)
                                .arg(f.baseline_m).toStdString();
        showLabelling();
        panels_.labelling->addFrame(toBgrMat(f.left), toBgrMat(f.right), calib,
                             QString("live frame %1").arg(f.index).toStdString());
    });
}

// The Experiments menu (ui/experiments_controller.h) drives the window's progress bar and log.
void MainWindow::connectExperiments() {
    experiments_ = new ExperimentsController(settings_, this);
    experiments_->buildMenu(menuBar());
    experiments_->setBusyReason([this] { return engine_->running() ? tr("a session runs") : QString(); });
    connect(experiments_, &ExperimentsController::refused, this, [this](const QString& why) {
        lastMessage_ = why;
        log(why), showStatus(why);
        emit sessionEnded(false);
    });
    connect(experiments_, &ExperimentsController::started, this, [this](const QString& line) {
        setBusy(true);
        pause_->setEnabled(false);
        teaching_->progressBar()->setRange(0, 0);
        teaching_->progressBar()->setFormat(tr("starting"));
        log(line);
    });
    connect(experiments_, &ExperimentsController::progress, this, [this](int value, int maximum, const QString& line) {
        if (maximum > 0) teaching_->progressBar()->setRange(0, maximum), teaching_->progressBar()->setValue(value);
        teaching_->progressBar()->setFormat(tr("step %v of %m"));
        if (!line.isEmpty()) teaching_->countsLabel()->setText(line);
    });
    connect(experiments_, &ExperimentsController::reported, this, [this](const QString& line) { log(line); });
    connect(experiments_, &ExperimentsController::notice, this, [this](const QString& line) { log(line), showStatus(line); });
    connect(experiments_, &ExperimentsController::finished, this, [this](bool ok, const QString& message) {
        lastMessage_ = message;
        log(message), showStatus(message.section('\n', 0, 0));
        teaching_->countsLabel()->setText(message);
        teaching_->progressBar()->setRange(0, 1), teaching_->progressBar()->setValue(ok ? 1 : 0);
        teaching_->progressBar()->setFormat(ok ? tr("done") : tr("not done"));
        if (!engine_->running()) setBusy(false);  // a session started after an emergency stop keeps it busy
        emit sessionEnded(ok);
    });
}

}  // namespace heft::ui
