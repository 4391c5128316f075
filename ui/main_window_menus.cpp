// The window's menus: File (databases), View (overlays and layouts), Tools (labelling,
// comparison), Experiments (ui/experiments_controller.h) and Help.
#include "ui/main_window.h"

#include "hw/settings.h"
#include "ui/experiments_controller.h"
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

// Databases: new, open, the recent ones; quit.
void MainWindow::buildFileMenu() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    auto* newDb = file->addAction(tr("&New database..."), QKeySequence::New, this, [this] {
        QString f = QFileDialog::getSaveFileName(this, tr("New object database"), QDir(userDatabasesDir()).filePath("objects.heftdb"),
                                                 tr("Heft databases (*.heftdb)"));
        if (!f.isEmpty()) openDatabase(f);
    });
    newDb->setToolTip(tr("Choose where the next arm training creates a database"));
    file->addAction(tr("&Open database..."), QKeySequence::Open, this, [this] {
        QString f = QFileDialog::getOpenFileName(this, tr("Open object database"), QFileInfo(database_->text()).absolutePath(),
                                                 tr("Heft databases (*.heftdb);;All files (*)"));
        if (!f.isEmpty()) openDatabase(f);
    });
    file->addAction(tr("Open &server database..."), this, [this] {
        bool ok = false;
        const QString current = isServerDatabase(database_->text()) ? database_->text() : QString("postgresql://");
        QString uri = QInputDialog::getText(this, tr("Open a PostgreSQL database"),
                                            tr("The lab's shared store, as a libpq URI (postgresql://user@host:port/dbname). "
                                               "The password comes from ~/.pgpass or PGPASSWORD, never from here."),
                                            QLineEdit::Normal, current, &ok)
                          .trimmed();
        if (ok && !uri.isEmpty()) openDatabase(uri);
    });
    recentMenu_ = file->addMenu(tr("Recent databases"));
    connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::fillRecentMenu);
    fillRecentMenu();
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
}

void MainWindow::fillRecentMenu() {
    recentMenu_->clear();
    const QStringList recent = QSettings().value("window/recentDatabases").toStringList();
    for (const QString& path : recent)
        recentMenu_->addAction(path, this, [this, path] { openDatabase(path); })->setEnabled(databaseExists(path));
    recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::openDatabase(const QString& path) {
    database_->setText(path);  // remembered as the window's database (textChanged)
    QStringList recent = QSettings().value("window/recentDatabases").toStringList();
    recent.removeAll(path);
    recent.prepend(path);
    constexpr int kRecentDatabases = 8;
    while (recent.size() > kRecentDatabases) recent.removeLast();
    QSettings().setValue("window/recentDatabases", recent);
    refreshDatabase();
    log(databaseExists(path) ? tr("database %1").arg(path) : tr("new database %1: train the arm to create it").arg(path));
}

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
        connect(a, &QAction::toggled, view_, [this, o = overlay](bool on) { view_->setOverlay(o, on); });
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
        connect(a, &QAction::triggered, view_, [this, l = l] { view_->setLayout(l); });
    }
    viewMenu->addAction(tr("Fit images (reset zoom)"), QKeySequence(Qt::Key_0), view_, &StereoView::resetZoom);
    viewMenu->addSeparator();
    viewMenu->addAction(tr("Reset 3D view"), cloud_, &PointCloudView::resetView);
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
    setup.arm = rig_->armSpec(), setup.calibration = rig_->calibrationFile();
    if (hw::isLiveCamera(rig_->sourceSpec().toStdString())) setup.camera = rig_->sourceSpec();
    setup.output = rig_->handEyeFile().isEmpty() ? QDir(userDataDir()).filePath("hand_eye.yml") : rig_->handEyeFile();
    rig_->disconnectArm();  // the calibration takes control of the arm
    handEye_ = new HandEyeDialog(settings_, setup, this);
    handEye_->setAttribute(Qt::WA_DeleteOnClose);
    connect(handEye_, &HandEyeDialog::saved, this, [this](const QString& path) {
        rig_->setHandEyeFile(path);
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
        if (!lastFrame_ || lastFrame_->left.isNull()) return log(tr("no live frame yet: press Start"));
        const LiveFrame& f = *lastFrame_;
        std::string calib = QString("{\"fx\": %1, \"fy\": %1, \"cx\": %2, \"cy\": %3, \"baseline_m\": %4}")
                                .arg(f.focal_px).arg((f.resolution.width() - 1) / 2.0).arg((f.resolution.height() - 1) / 2.0)
                                .arg(f.baseline_m).toStdString();
        showLabelling();
        labelling_->addFrame(toBgrMat(f.left), toBgrMat(f.right), calib,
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
        progress_->setRange(0, 0);
        progress_->setFormat(tr("starting"));
        log(line);
    });
    connect(experiments_, &ExperimentsController::progress, this, [this](int value, int maximum, const QString& line) {
        if (maximum > 0) progress_->setRange(0, maximum), progress_->setValue(value);
        progress_->setFormat(tr("step %v of %m"));
        if (!line.isEmpty()) counts_->setText(line);
    });
    connect(experiments_, &ExperimentsController::reported, this, [this](const QString& line) { log(line); });
    connect(experiments_, &ExperimentsController::finished, this, [this](bool ok, const QString& message) {
        lastMessage_ = message;
        log(message), showStatus(message.section('\n', 0, 0));
        counts_->setText(message);
        progress_->setRange(0, 1), progress_->setValue(ok ? 1 : 0);
        progress_->setFormat(ok ? tr("done") : tr("not done"));
        setBusy(false);
        emit sessionEnded(ok);
    });
}

}  // namespace heft::ui
