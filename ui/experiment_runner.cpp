#include "ui/experiment_runner.h"

#include "core/io/atomic_file.h"
#include "core/io/json_text.h"

#include <nlohmann/json.hpp>

#include <QMetaObject>

namespace heft::ui {

namespace hx = hw::experiments;

QString experimentName(const ExperimentOptions& options) {
    if (auto* t = std::get_if<hx::PaperTableOptions>(&options)) return QString::fromStdString(t->table);
    return std::holds_alternative<hx::Fig8Options>(options) ? QString("fig8") : QString("aspects");
}

ExperimentRunner::ExperimentRunner(QObject* parent) : QObject(parent) {}

ExperimentRunner::~ExperimentRunner() {
    stop_ = true;
    if (worker_.joinable()) worker_.join();
}

void ExperimentRunner::start(const ExperimentOptions& options, const std::vector<std::string>& assignments,
                             const QString& jsonOut) {
    if (running_) return;
    if (worker_.joinable()) worker_.join();  // the last one has finished: its thread is ending
    name_ = experimentName(options), jsonOut_ = jsonOut, result_ = {};
    stop_ = false, running_ = true;
    worker_ = std::thread([this, options, assignments] { run(options, assignments); });
}

void ExperimentRunner::cancel() {
    if (running_) stop_ = true;  // polled between frames, scenes and steps
}

void ExperimentRunner::run(ExperimentOptions options, std::vector<std::string> assignments) {
    auto result = std::make_shared<ExperimentResult>();
    hx::ExperimentHooks hooks;
    hooks.progress = [this](int step, int steps, const std::string& line) {
        QMetaObject::invokeMethod(this, [this, step, steps, l = QString::fromStdString(line)] {
            emit progress(step, steps, l);
        }, Qt::QueuedConnection);
    };
    hooks.report = [this](const std::string& line) {
        QMetaObject::invokeMethod(this, [this, l = QString::fromStdString(line)] { emit reported(l); }, Qt::QueuedConnection);
    };
    hooks.stopRequested = [this] { return stop_.load(); };
    try {
        hw::Settings settings;
        settings.registry().setAssignments(assignments);
        settings.validate();
        nlohmann::json doc;
        if (auto* t = std::get_if<hx::PaperTableOptions>(&options)) {
            *result = hx::runPaperTable(*t, settings, hooks);
            doc = hx::toJson(std::get<hx::PaperTableResult>(*result));
        } else if (auto* f = std::get_if<hx::Fig8Options>(&options)) {
            *result = hx::runFig8(*f, settings, hooks);
            doc = hx::toJson(std::get<hx::Fig8Result>(*result));
        } else {
            *result = hx::runAspects(std::get<hx::AspectsOptions>(options), settings, hooks);
            doc = hx::toJson(std::get<hx::AspectsResult>(*result));
        }
        // A stop during the last step (scoring, which has no stop point) still counts: nothing is written.
        if (stop_) throw hx::ExperimentStopped("stopped at its end");
        writeFileAtomically(jsonOut_.toStdString(), jsonText(doc, 2) + "\n");  // as `heft experiment --json` writes it
        done(true, tr("%1 written to %2\n%3").arg(name_, jsonOut_, summarise(*result)), result);
    } catch (const hx::ExperimentStopped&) {
        done(false, tr("%1 cancelled (its output file was not written)").arg(name_), nullptr);
    } catch (const hw::SessionStopped&) {
        done(false, tr("%1 cancelled (its output file was not written)").arg(name_), nullptr);
    } catch (const std::exception& e) {
        done(false, tr("%1 failed: %2").arg(name_, QString::fromStdString(e.what())), nullptr);
    } catch (...) {  // nothing may leave the worker thread: it would end the window
        done(false, tr("%1 failed: an unexpected error").arg(name_), nullptr);
    }
}

void ExperimentRunner::done(bool ok, const QString& message, std::shared_ptr<ExperimentResult> result) {
    QMetaObject::invokeMethod(this, [this, ok, message, result] {
        if (result) result_ = std::move(*result);
        running_ = false;
        emit finished(ok, message);
    }, Qt::QueuedConnection);
}

QString ExperimentRunner::summarise(const ExperimentResult& result) {
    QStringList lines;
    if (auto* a = std::get_if<hx::AspectsResult>(&result)) {
        for (const auto& m : a->motions)
            lines << tr("  %1: detected %2 over every view, false %3").arg(QString::fromStdString(m.motion))
                         .arg(m.detected, 0, 'f', 3).arg(m.falseRate, 0, 'f', 4);
    } else if (auto* t = std::get_if<hx::PaperTableResult>(&result)) {
        for (const auto& row : t->rows) {
            const eval::FeatureCounts c = row.total.scaled(1.0 / t->options.objects);
            lines << tr("  %1: true arm %2, true object %3, false arm %4, false object %5 (object precision %6)")
                         .arg(QString::fromStdString(row.config))
                         .arg(c.true_arm, 0, 'f', 1).arg(c.true_object, 0, 'f', 1)
                         .arg(c.false_arm, 0, 'f', 1).arg(c.false_object, 0, 'f', 1)
                         .arg(c.objectPrecision(), 0, 'f', 3);
        }
    } else if (auto* f = std::get_if<hx::Fig8Result>(&result)) {
        const TestSetScore& a = f->autoFinal();
        const TestSetScore& m = f->manual.score;
        lines << tr("  autonomous: detected %1, false %2; manual: detected %3, false %4")
                     .arg(a.detected.mean, 0, 'f', 3).arg(a.falseRate, 0, 'f', 4)
                     .arg(m.detected.mean, 0, 'f', 3).arg(m.falseRate, 0, 'f', 4);
    }
    return lines.join('\n');
}

}  // namespace heft::ui
