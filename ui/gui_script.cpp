#include "ui/gui_script.h"

#include "core/error.h"
#include "ui/main_window.h"
#include "ui/database_controller.h"
#include "ui/teaching_controller.h"
#include "ui/scene_panel.h"
#include "ui/point_cloud_view.h"
#include "ui/aspects_plot.h"
#include "ui/experiments_controller.h"
#include "ui/compare_panel.h"
#include "ui/labelling_panel.h"
#include "ui/rgbd_panel.h"
#include "ui/snapshot_review.h"
#include "ui/stereo_view.h"

#include <QListWidget>

#include <QAction>
#include <QDir>
#include <QFile>
#include <QLineEdit>
#include <QSpinBox>
#include <QTextStream>
#include <QElapsedTimer>
#include <QTimer>

#include <memory>

#include <iostream>

namespace heft::ui {

GuiScript::GuiScript(MainWindow& window, const QString& path, QString screenshotDir, QObject* parent)
    : QObject(parent), window_(window), dir_(std::move(screenshotDir)) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) throw Error(path.toStdString() + ": cannot read the script");
    QTextStream in(&f);
    while (!in.atEnd()) {
        QString line = in.readLine().trimmed();
        if (!line.isEmpty() && !line.startsWith('#')) lines_ << line;
    }
    if (!dir_.isEmpty()) QDir().mkpath(dir_);
    connect(&window_, &MainWindow::sessionEnded, this, [this](bool ok) {
        if (!waiting_) return;
        waiting_ = false;
        if (!ok) return fail(window_.lastSessionMessage());
        std::cerr << "heft gui: " << window_.lastSessionMessage().toStdString() << '\n';
        QTimer::singleShot(0, this, &GuiScript::next);
    });
}

void GuiScript::start() { QTimer::singleShot(500, this, &GuiScript::next); }

void GuiScript::fail(const QString& why) {
    std::cerr << "heft gui: script line " << at_ << ": " << why.toStdString() << '\n';
    emit finished(2);
}

void GuiScript::screenshot(const QString& name) {
    if (dir_.isEmpty()) return;
    window_.grab().save(QDir(dir_).filePath(name + "-window.png"));
    window_.panels().view->grab().save(QDir(dir_).filePath(name + "-stereo.png"));
    window_.panels().scene->cloud()->grabFramebuffer().save(QDir(dir_).filePath(name + "-3d.png"));
    if (window_.panels().review->snapshotCount() > 0)
        window_.panels().review->grab().save(QDir(dir_).filePath(name + "-review.png"));
    if (window_.panels().labelling->isVisible()) window_.panels().labelling->grab().save(QDir(dir_).filePath(name + "-labelling.png"));
    if (window_.panels().compare->isVisible()) window_.panels().compare->grab().save(QDir(dir_).filePath(name + "-compare.png"));
    if (window_.panels().rgbd->isVisible()) window_.panels().rgbd->grab().save(QDir(dir_).filePath(name + "-rgbd.png"));
    if (window_.experiments()->aspectsPlot() && window_.experiments()->aspectsPlot()->isVisible())
        window_.experiments()->aspectsPlot()->grab().save(QDir(dir_).filePath(name + "-aspects.png"));
}

// Each command that waits for something goes on (next) or fails by itself.

void GuiScript::expectRecognized(const QString& arg) {
    // Preview until a frame shows NAME recognised, or fail after the seconds given.
    QString name = arg.section(' ', 0, -2), seconds = arg.section(' ', -1);
    window_.recognizeAction()->setChecked(true);
    window_.start();
    auto* timer = new QTimer(this);
    auto deadline = std::make_shared<QElapsedTimer>();
    deadline->start();
    connect(timer, &QTimer::timeout, this, [this, timer, deadline, name, limit = seconds.toDouble()] {
        auto f = window_.panels().view->frame();
        bool seen = false;
        if (f)
            for (const auto& d : f->detections) seen |= d.object == name;
        if (!seen && deadline->elapsed() < limit * 1000) return;
        timer->deleteLater();
        window_.stop();
        if (!seen) return fail("'" + name + "' was not recognised within " + QString::number(limit) + " s");
        std::cerr << "heft gui: recognised " << name.toStdString() << '\n';
        next();
    });
    timer->start(100);
}

// The database list's object NAME selected (the message says when there is none).
bool GuiScript::selectObject(const QString& name) {
    auto items = window_.database()->objectList()->findItems(name + ":", Qt::MatchStartsWith);
    if (items.isEmpty()) return fail("the database list has no object '" + name + "'"), false;
    window_.database()->objectList()->setCurrentItem(items.front());
    return true;
}

// False when it failed (fail() said why).
bool GuiScript::setView(const QString& arg) {
    // view auto|both|left|right [ZOOM]: the stereo view's layout and zoom (about its centre).
    auto* view = window_.panels().view;
    QString which = arg.section(' ', 0, 0);
    if (which == "left") view->setLayout(StereoView::Layout::LeftOnly);
    else if (which == "right") view->setLayout(StereoView::Layout::RightOnly);
    else if (which == "both") view->setLayout(StereoView::Layout::SideBySide);
    else if (which == "auto") view->setLayout(StereoView::Layout::Auto);
    else return fail("view takes auto, both, left or right, not '" + which + "'"), false;
    if (QString z = arg.section(' ', 1, 1); !z.isEmpty()) view->setZoom(z.toDouble(), QPointF(view->width() / 2.0, view->height() / 2.0));
    return true;
}

void GuiScript::compare(const QString& arg) {
    // compare A B TESTSET: the comparison mode on two databases and a test set; waits for it.
    QStringList w = arg.split(' ', Qt::SkipEmptyParts);
    if (w.size() != 3) return fail("compare takes A B TESTSET");
    window_.showComparison();
    auto* panel = window_.panels().compare;
    panel->setInputs(w[0], w[1], w[2]);
    connect(panel, &ComparePanel::finished, this, [this](bool ok, const QString& m) {
        if (!ok) return fail(m);
        QTimer::singleShot(0, this, &GuiScript::next);
    }, Qt::SingleShotConnection);
    panel->compare();
}

void GuiScript::rgbd(const QString& cmd, const QString& arg) {
    // rgbd-learn K NAME: the RGB-D dock captures simulated object K alone and learns it as NAME
    // into the window's database; rgbd-scene SCENE OBJECTS: captures a cluttered scene and
    // names its clusters with the database's RGB-D objects.
    QStringList w = arg.split(' ', Qt::SkipEmptyParts);
    if (w.size() < 2) return fail(cmd + (cmd == "rgbd-learn" ? " takes K NAME" : " takes SCENE OBJECTS"));
    auto* panel = window_.panels().rgbd;
    window_.showRgbd();
    const bool learn = cmd == "rgbd-learn";
    const QString name = w.mid(1).join(' ');
    if (learn) panel->captureSimulatedObject(w[0].toInt());
    else panel->captureSimulatedScene(w[0].toInt(), w[1].toInt());
    auto* timer = new QTimer(this);
    connect(timer, &QTimer::timeout, this, [this, timer, panel, learn, name] {
        if (panel->busy()) return;
        timer->deleteLater();
        const QString database = window_.database()->pathEdit()->text();
        if (panel->clusterCount() < 1) return fail(panel->message());
        if (learn) {
            panel->setClusterName(0, name);
            if (panel->learnNamed(database) < 1) return fail(panel->message());
        } else if (!panel->recognize(database)) {
            return fail(panel->message());
        }
        next();
    });
    timer->start(100);
}

// experiment NAME OBJECTS [SNAPSHOTS]: runs it as the Experiments menu does, waits.
void GuiScript::experiment(const QString& arg) {
    QStringList words = arg.split(' ', Qt::SkipEmptyParts);
    bool objectsOk = false, snapshotsOk = true;
    const int objects = words.size() >= 2 ? words[1].toInt(&objectsOk) : 0;
    const int snapshots = words.size() >= 3 ? words[2].toInt(&snapshotsOk) : 0;
    if (words.size() < 2 || words.size() > 3 || !objectsOk || !snapshotsOk) return fail("experiment takes NAME OBJECTS [SNAPSHOTS]");
    ExperimentOptions options;
    if (words[0] == "fig8") {
        hw::experiments::Fig8Options f;
        f.objects = objects;
        if (snapshots > 0) f.snapshots = snapshots;
        options = f;
    } else if (words[0] == "aspects") {
        hw::experiments::AspectsOptions a;
        a.objects = objects;
        options = a;
    } else {
        hw::experiments::PaperTableOptions t;
        t.table = words[0].toStdString(), t.objects = objects, t.snapshots = snapshots;
        options = t;
    }
    QString out = QDir(dir_.isEmpty() ? QDir::tempPath() : dir_).filePath(words[0] + ".json");
    waiting_ = true;
    window_.runExperiment(options, out);
}

void GuiScript::next() {
    if (at_ >= lines_.size()) return emit finished(0);
    const QString line = lines_[at_++];
    const QString cmd = line.section(' ', 0, 0), arg = line.section(' ', 1).trimmed();
    std::cerr << "heft gui: " << line.toStdString() << '\n';
    if (cmd == "database") {
        window_.database()->pathEdit()->setText(arg);
        window_.database()->refresh();
    } else if (cmd == "snapshots") {
        window_.teaching()->snapshotsSpin()->setValue(arg.toInt());
    } else if (cmd == "train-arm" || cmd == "teach") {
        waiting_ = true;
        if (cmd == "teach") window_.teaching()->objectEdit()->setText(arg), window_.teaching()->teachObject();
        else window_.teaching()->trainArm();
        return;  // sessionEnded continues
    } else if (cmd == "refine") {
        waiting_ = true;
        window_.refineObjects(RefineController::Confirmation::Unattended);  // the script is the operator's answer
        return;
    } else if (cmd == "recognize") {
        window_.recognizeAction()->setChecked(arg == "on");
    } else if (cmd == "preview") {
        window_.start();
        QTimer::singleShot(int(arg.toDouble() * 1000), this, [this] {
            window_.stop();
            next();
        });
        return;
    } else if (cmd == "expect-recognized") {
        return expectRecognized(arg);
    } else if (cmd == "review") {
        // Opens NAME's snapshots in the review panel, as the browser's Review button does.
        if (!selectObject(arg)) return;
        if (!window_.database()->reviewSelected()) return fail(window_.lastSessionMessage());
    } else if (cmd == "model") {
        // Shows NAME's all-aspect model in the 3D view, as the browser's 3D model button does.
        if (!selectObject(arg)) return;
        if (!window_.database()->showSelectedModel()) return fail(window_.lastSessionMessage());
    } else if (cmd == "view") {
        if (!setView(arg)) return;
    } else if (cmd == "experiment") {
        return experiment(arg);
    } else if (cmd == "labelling") {
        // labelling TESTSET: opens the test set in the labelling mode.
        window_.showLabelling();
        if (!window_.panels().labelling->openTestSet(arg)) return fail(window_.panels().labelling->message());
    } else if (cmd == "aspects-plot") {
        // aspects-plot FILE: the plot of an aspects result (heft experiment aspects --json FILE).
        if (!window_.experiments()->showAspectsPlot(arg)) return fail(arg + " is not an aspects result");
    } else if (cmd == "compare") {
        return compare(arg);
    } else if (cmd == "rgbd-learn" || cmd == "rgbd-scene") {
        return rgbd(cmd, arg);
    } else if (cmd == "set") {
        if (!window_.setParameter(arg)) return fail(window_.lastSessionMessage());
    } else if (cmd == "screenshot") {
        screenshot(arg);
    } else if (cmd == "quit") {
        return emit finished(0);
    } else {
        return fail("unknown command '" + cmd + "'");
    }
    QTimer::singleShot(0, this, &GuiScript::next);
}

}  // namespace heft::ui
