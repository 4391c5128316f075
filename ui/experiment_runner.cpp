#include "ui/experiment_runner.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcessEnvironment>

namespace heft::ui {

ExperimentRunner::ExperimentRunner(QObject* parent) : QObject(parent) {
    process_.setProcessChannelMode(QProcess::SeparateChannels);
    connect(&process_, &QProcess::readyReadStandardError, this, &ExperimentRunner::readProgress);
    connect(&process_, &QProcess::readyReadStandardOutput, this, [this] { process_.readAllStandardOutput(); });
    connect(&process_, &QProcess::finished, this, [this](int code, QProcess::ExitStatus status) {
        readProgress();
        if (cancelled_) emit finished(false, tr("%1 cancelled (its output file was not written)").arg(name_));
        else if (status != QProcess::NormalExit || code != 0)
            emit finished(false, tr("%1 failed (exit %2): %3").arg(name_).arg(code).arg(lastLine_));
        else emit finished(true, tr("%1 written to %2\n%3").arg(name_, jsonOut_, summarise(jsonOut_)));
    });
    connect(&process_, &QProcess::errorOccurred, this, [this](QProcess::ProcessError e) {
        if (e == QProcess::FailedToStart)
            emit finished(false, tr("%1 did not start: %2").arg(name_, process_.errorString()));
    });
}

ExperimentRunner::~ExperimentRunner() {
    if (running()) {
        process_.kill();
        process_.waitForFinished(3000);
    }
}

void ExperimentRunner::start(const QString& program, const QString& name, const QStringList& args,
                             const QString& jsonOut) {
    if (running()) return;
    name_ = name, jsonOut_ = jsonOut, partial_.clear(), lastLine_.clear(), cancelled_ = false;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("HEFT_PROGRESS", "jsonl");  // structured progress, not text to parse
    process_.setProcessEnvironment(env);
    process_.start(program, QStringList{"experiment", name} + args + QStringList{"--json", jsonOut});
}

void ExperimentRunner::cancel() {
    if (!running()) return;
    cancelled_ = true;
    process_.kill();  // the command writes its JSON only at the end: nothing half-written remains
}

void ExperimentRunner::readProgress() {
    partial_ += QString::fromUtf8(process_.readAllStandardError());
    qsizetype end;
    while ((end = partial_.indexOf('\n')) >= 0) {
        QString line = partial_.left(end).trimmed();
        partial_.remove(0, end + 1);
        if (line.isEmpty()) continue;
        // Progress arrives as JSON lines (HEFT_PROGRESS=jsonl); anything else is a message (an error).
        QJsonObject j = line.startsWith('{') ? QJsonDocument::fromJson(line.toUtf8()).object() : QJsonObject();
        if (j.contains("progress")) {
            lastLine_ = j.value("progress").toString();
            emit progress(j.value("step").toInt(), j.value("steps").toInt(), lastLine_);
        } else {
            lastLine_ = line;
            emit progress(0, 0, line);
        }
    }
}

QString ExperimentRunner::summarise(const QString& jsonFile) {
    QFile f(jsonFile);
    if (!f.open(QIODevice::ReadOnly)) return tr("(no result file)");
    QJsonObject doc = QJsonDocument::fromJson(f.readAll()).object();
    QStringList lines;
    if (doc.value("experiment").toString() == "aspects") {
        for (const auto& r : doc.value("summary").toArray()) {
            QJsonObject s = r.toObject();
            if (s.value("object").toString() == "all")
                lines << tr("  %1: detected %2 over every view, false %3").arg(s.value("motion").toString())
                             .arg(s.value("detected").toDouble(), 0, 'f', 3).arg(s.value("false").toDouble(), 0, 'f', 4);
        }
        return lines.join('\n');
    }
    for (const auto& r : doc.value("rows").toArray()) {
        QJsonObject row = r.toObject();
        lines << tr("  %1: true arm %2, true object %3, false arm %4, false object %5 (object precision %6)")
                     .arg(row.value("config").toString())
                     .arg(row.value("true_arm").toDouble(), 0, 'f', 1).arg(row.value("true_object").toDouble(), 0, 'f', 1)
                     .arg(row.value("false_arm").toDouble(), 0, 'f', 1).arg(row.value("false_object").toDouble(), 0, 'f', 1)
                     .arg(row.value("object_precision").toDouble(), 0, 'f', 3);
    }
    if (doc.contains("auto_final")) {
        QJsonObject a = doc.value("auto_final").toObject(), m = doc.value("manual").toObject();
        lines << tr("  autonomous: detected %1, false %2; manual: detected %3, false %4")
                     .arg(a.value("detected").toDouble(), 0, 'f', 3).arg(a.value("false").toDouble(), 0, 'f', 4)
                     .arg(m.value("detected").toDouble(), 0, 'f', 3).arg(m.value("false").toDouble(), 0, 'f', 4);
    }
    return lines.join('\n');
}

}  // namespace heft::ui
