#pragma once
// Runs one of the paper's experiments (`heft experiment NAME ...`) as a child process, so that the
// window stays responsive and Stop can cancel it at any moment; its progress lines drive a
// progress bar and its JSON result is summarised for the log.
#include <QObject>
#include <QProcess>
#include <QString>
#include <QStringList>

namespace heft::ui {

class ExperimentRunner : public QObject {
    Q_OBJECT
public:
    explicit ExperimentRunner(QObject* parent = nullptr);
    ~ExperimentRunner() override;
    // program: the heft executable; args after "experiment NAME"; the result goes to jsonOut.
    void start(const QString& program, const QString& name, const QStringList& args, const QString& jsonOut);
    void cancel();
    bool running() const { return process_.state() != QProcess::NotRunning; }
    const QString& lastName() const { return name_; }      // of the experiment started last
    const QString& lastResult() const { return jsonOut_; }  // its JSON result
    // One line per row of a table's result, or Figure 8's final figures.
    static QString summarise(const QString& jsonFile);

signals:
    // value/maximum from the last "k/n" of a progress line (maximum 0: no count in it).
    void progress(int value, int maximum, QString line);
    void finished(bool ok, QString message);

private:
    void readProgress();
    QProcess process_;
    QString name_, jsonOut_, partial_, lastLine_;
    bool cancelled_ = false;
};

}  // namespace heft::ui
