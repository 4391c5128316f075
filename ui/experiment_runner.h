#pragma once
// Runs one of the experiments of hw/experiments (Tables 1-3, Figure 8, aspects) on a worker
// thread of its own, the same function `heft experiment` runs: the window stays responsive, the
// progress drives its bar, Stop cancels it at the next frame or step (nothing is written then), and
// the finished experiment hands over its typed result, which the window summarises and plots.
//
// In the window's process, not a child's: an experiment reports every failure it meets (bad
// parameters, a texture folder that does not load, a full disk, memory) as an exception, caught
// here and said in the log, and it shares nothing with the window but its own copy of the
// parameters; docs/architecture.md says why the child process was given up.
#include "hw/experiments/aspects_experiment.h"
#include "hw/experiments/fig8_experiment.h"
#include "hw/experiments/paper_tables_experiment.h"

#include <QObject>
#include <QString>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <variant>
#include <vector>

namespace heft::ui {

using ExperimentOptions = std::variant<hw::experiments::PaperTableOptions, hw::experiments::Fig8Options,
                                       hw::experiments::AspectsOptions>;
using ExperimentResult = std::variant<std::monostate, hw::experiments::PaperTableResult, hw::experiments::Fig8Result,
                                      hw::experiments::AspectsResult>;

// The experiment's name as `heft experiment` takes it: table1..3, fig8, aspects.
QString experimentName(const ExperimentOptions& options);

class ExperimentRunner : public QObject {
    Q_OBJECT
public:
    explicit ExperimentRunner(QObject* parent = nullptr);
    ~ExperimentRunner() override;  // a running experiment is stopped and waited for
    // assignments: parameters ("name=value") set on the experiment's own parameters; the result's
    // JSON goes to jsonOut when it finishes.
    void start(const ExperimentOptions& options, const std::vector<std::string>& assignments, const QString& jsonOut);
    void cancel();
    bool running() const { return running_; }
    const QString& lastName() const { return name_; }          // of the experiment started last
    const QString& lastJson() const { return jsonOut_; }       // its JSON result
    const ExperimentResult& lastResult() const { return result_; }  // after finished(true)
    // One line per row of a table's result, Figure 8's final figures, or the aspects per motion.
    static QString summarise(const ExperimentResult& result);

signals:
    void progress(int value, int maximum, QString line);
    void reported(QString line);  // a line of the result as it is found
    void finished(bool ok, QString message);

private:
    void run(ExperimentOptions options, std::vector<std::string> assignments);
    void done(bool ok, const QString& message, std::shared_ptr<ExperimentResult> result);
    std::thread worker_;
    std::atomic<bool> running_{false}, stop_{false};
    QString name_, jsonOut_;
    ExperimentResult result_;
};

}  // namespace heft::ui
