#pragma once
// The window's Experiments menu: the paper's evaluation (Tables 1-3, Figure 8) and the aspects
// experiment run on the simulated rig by ExperimentRunner (the function `heft experiment` runs),
// with the window's parameters; the aspects result plotted from its typed result, or from a saved
// one. The window wires its progress bar, log and busy state to the signals.
#include "ui/experiment_runner.h"

#include <QObject>

#include <functional>
#include <QString>

class QMenuBar;
class QWidget;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class AspectsPlot;

class ExperimentsController : public QObject {
    Q_OBJECT
public:
    ExperimentsController(hw::Settings& settings, QWidget* window);
    void buildMenu(QMenuBar* bar);
    // Runs `options` with the window's parameters (each one changed from its default is set on the
    // experiment's own); the JSON result goes to jsonOut. finished() reports it.
    // Refused (refused()) while one runs or `busyReason` says why not (a session of the window).
    void run(const ExperimentOptions& options, const QString& jsonOut);
    void setBusyReason(std::function<QString()> busyReason) { busyReason_ = std::move(busyReason); }
    void cancel() { runner_->cancel(); }
    bool running() const { return runner_->running(); }
    const ExperimentRunner* runner() const { return runner_; }
    AspectsPlot* aspectsPlot() const { return plot_; }  // null until one was shown
    void showAspectsPlot(const hw::experiments::AspectsResult& result);
    bool showAspectsPlot(const QString& jsonFile);  // a saved result; false when it is not one

signals:
    void started(const QString& line);
    void refused(const QString& why);
    void progress(int value, int maximum, const QString& line);
    void reported(const QString& line);
    void notice(const QString& line);  // for the status bar too
    void finished(bool ok, const QString& message);

private:
    AspectsPlot* plot();
    // The dialog's object count (HEFT_NO_DIALOGS: the default); false when the operator cancels.
    bool askObjects(const QString& title, const QString& question, int def, int min, int& objects);
    QString resultPath(const QString& name) const;
    hw::Settings& settings_;
    QWidget* window_;
    ExperimentRunner* runner_;
    AspectsPlot* plot_ = nullptr;
    std::function<QString()> busyReason_;
};

}  // namespace heft::ui
