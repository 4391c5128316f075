#include "ui/experiments_controller.h"

#include "hw/settings.h"
#include "ui/aspects_plot.h"
#include "ui/user_paths.h"

#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenu>
#include <QMenuBar>

namespace heft::ui {

namespace hx = hw::experiments;

ExperimentsController::ExperimentsController(hw::Settings& settings, QWidget* window)
    : QObject(window), settings_(settings), window_(window), runner_(new ExperimentRunner(this)) {
    connect(runner_, &ExperimentRunner::progress, this, &ExperimentsController::progress);
    connect(runner_, &ExperimentRunner::reported, this, &ExperimentsController::reported);
    connect(runner_, &ExperimentRunner::finished, this, [this](bool ok, const QString& message) {
        emit finished(ok, message);
        if (auto* aspects = std::get_if<hx::AspectsResult>(&runner_->lastResult()); ok && aspects) showAspectsPlot(*aspects);
    });
}

bool ExperimentsController::askObjects(const QString& title, const QString& question, int def, int min, int& objects) {
    bool ok = true;
    objects = def;
    if (!qEnvironmentVariableIsSet("HEFT_NO_DIALOGS")) objects = QInputDialog::getInt(window_, title, question, def, min, 10, 1, &ok);
    return ok;
}

QString ExperimentsController::resultPath(const QString& name) const {
    return QDir(userDataDir()).filePath(QString("experiments/%1-%2.json").arg(name, QDateTime::currentDateTime().toString("yyyyMMdd-hhmmss")));
}

void ExperimentsController::buildMenu(QMenuBar* bar) {
    QMenu* menu = bar->addMenu(tr("&Experiments"));
    const std::pair<const char*, const char*> tables[] = {{"table1", QT_TR_NOOP("Table 1: arm and object features...")},
                                                          {"table2", QT_TR_NOOP("Table 2: a moving distractor...")},
                                                          {"table3", QT_TR_NOOP("Table 3: refinement across objects...")},
                                                          {"fig8", QT_TR_NOOP("Figure 8: autonomous vs manual database...")}};
    for (const auto& [name, label] : tables)
        menu->addAction(tr(label), this, [this, name = QString(name)] {
            int objects = 3;
            if (!askObjects(tr("Experiment %1").arg(name), tr("Objects to teach, 2 to 10 (the paper: 10; more take longer):"), 3, 2, objects))
                return;
            ExperimentOptions options;
            if (name == "fig8") {
                hx::Fig8Options f;
                f.objects = objects;
                options = f;
            } else {
                hx::PaperTableOptions t;
                t.table = name.toStdString(), t.objects = objects;
                options = t;
            }
            run(options, resultPath(name));
        });
    // Issue 22: every object taught with the square and with the all-aspect motion, recognised
    // from every side; the result is plotted.
    menu->addSeparator();
    menu->addAction(tr("Aspects: recognition from every side..."), this, [this] {
        hx::AspectsOptions a;
        if (!askObjects(tr("Experiment aspects"), tr("Cubes to teach with both motions, 1 to 10 (each takes a few minutes):"), 2, 1, a.objects))
            return;
        run(a, resultPath("aspects"));
    });
    menu->addAction(tr("Aspects plot of a result..."), this, [this] {
        QString f = QFileDialog::getOpenFileName(window_, tr("Aspects result"), QDir(userDataDir()).filePath("experiments"),
                                                 tr("Experiment results (*.json)"));
        if (!f.isEmpty() && !showAspectsPlot(f)) emit notice(tr("%1 is not an aspects result").arg(f));
    });
}

void ExperimentsController::run(const ExperimentOptions& options, const QString& jsonOut) {
    if (QString why = running() ? tr("an experiment runs") : busyReason_ ? busyReason_() : QString(); !why.isEmpty())
        return emit refused(tr("Stop what is running before starting an experiment (%1)").arg(why));
    QDir().mkpath(QFileInfo(jsonOut).absolutePath());
    std::vector<std::string> assignments;  // the parameters as the window has them: every one changed
    for (const auto& p : settings_.registry().list())
        if (std::string v = settings_.registry().get(p.name); v != p.defaultValue) assignments.push_back(p.name + "=" + v);
    const QString name = experimentName(options);
    int objects = std::visit([](const auto& o) { return o.objects; }, options);
    emit started(tr("experiment %1 with %2 objects started (Stop cancels it)").arg(name).arg(objects));
    runner_->start(options, assignments, jsonOut);
}

AspectsPlot* ExperimentsController::plot() {
    if (!plot_) {
        plot_ = new AspectsPlot(window_);
        plot_->setWindowFlag(Qt::Window);
        plot_->setWindowTitle(tr("Heft: recognition from every side"));
        plot_->resize(900, 600);
    }
    return plot_;
}

void ExperimentsController::showAspectsPlot(const hx::AspectsResult& result) {
    plot()->show(result);
    plot_->show(), plot_->raise();
}

bool ExperimentsController::showAspectsPlot(const QString& jsonFile) {
    bool ok = plot()->load(jsonFile);
    plot_->show(), plot_->raise();
    return ok;
}

}  // namespace heft::ui
