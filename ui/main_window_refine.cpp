// The window's Refine: cross-object refinement planned on a worker thread, asked about when it
// would relabel more than a few features, and written in one transaction.
#include "ui/main_window.h"

#include "core/db/object_database.h"
#include "core/db/refine_stored.h"
#include "core/error.h"
#include "hw/settings.h"
#include "ui/background.h"
#include "ui/live_engine.h"

#include <QAction>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>

namespace heft::ui {

namespace {

size_t featuresToArm(const db::RefinementPlan& plan) { return plan.summary.report.marked; }

// "cube 906 -> 448 object features, mug 412 -> 400": what the operator is asked to accept.
QString relabellingText(const db::RefinementPlan& plan) {
    QStringList lines;
    for (const auto& o : plan.perObject)
        if (o.toArm > 0)
            lines << MainWindow::tr("'%1': %2 -> %3 object features (%4 to the arm)")
                         .arg(QString::fromStdString(o.object)).arg(o.objectFeatures).arg(o.objectFeatures - o.toArm).arg(o.toArm);
    return lines.join('\n');
}

}  // namespace

void MainWindow::refineObjects(RefineConfirmation confirmation) {
    if (engine_->running()) return;
    // A question still open belongs to an older plan.
    pendingRefinement_.reset();
    if (refineQuestion_) refineQuestion_->close();
    QString path = database_->text();
    RefineParams params = settings_.refine;
    params.enabled = true;
    setBusy(true);
    pause_->setEnabled(false);  // nothing to hold: refinement runs to its end or is cancelled
    progress_->setRange(0, 0);  // busy: refinement reports no steps
    progress_->setFormat(tr("refining"));
    log(tr("refinement started (Stop cancels it: nothing is written)"));
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    refineCancel_ = cancel;
    auto message = std::make_shared<QString>();
    auto plan = std::make_shared<std::optional<db::RefinementPlan>>();
    auto ok = std::make_shared<bool>(true);
    const bool ask = confirmation == RefineConfirmation::Ask;
    runInBackground(this, [path, params, cancel, message, plan, ok, ask] {
        try {
            db::ObjectDatabase database(path.toStdString(), db::ObjectDatabase::Access::ReadWrite);
            *plan = db::planRefinement(database, params);
            if (!*plan) throw Error("refinement compares objects: teach at least two first");
            if (cancel->load()) throw Error("refinement cancelled: the database is unchanged");
            if (!ask || featuresToArm(**plan) <= kRefineAskAbove) db::applyRefinement(database, **plan);
            *message = MainWindow::tr("refinement across %1 objects: %2 snapshot pairs compared, %3 object features marked arm")
                           .arg((*plan)->summary.objects).arg((*plan)->summary.report.compared).arg(featuresToArm(**plan));
        } catch (const std::exception& e) {
            *message = QString::fromStdString(e.what()), *ok = false;
        }
    }, [this, message, plan, ok, ask] {
        refineCancel_.reset();
        if (!*ok || !ask || featuresToArm(**plan) <= kRefineAskAbove) return finishRefinement(*ok, *message);
        // Many features would change: the operator decides, and nothing is written until then.
        pendingRefinement_ = std::make_shared<const db::RefinementPlan>(std::move(**plan));
        setBusy(false);
        progress_->setRange(0, 1), progress_->setValue(0);
        progress_->setFormat(tr("refinement waits for your answer"));
        const QString question = tr("Refinement would move %1 object features to the arm:\n%2\nApply it?")
                                     .arg(featuresToArm(*pendingRefinement_)).arg(relabellingText(*pendingRefinement_));
        log(question.simplified()), showStatus(tr("Refinement waits for your answer (Apply or Keep as it is)"));
        emit refinementProposed(question);
        if (qEnvironmentVariableIsSet("HEFT_NO_DIALOGS")) return;
        // Beside the window, not modal: the emergency stop and everything else stay usable.
        auto* box = new QMessageBox(QMessageBox::Question, tr("Refine across objects"), question, QMessageBox::NoButton, this);
        box->setObjectName("refineQuestion");
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->setModal(false);
        auto* apply = box->addButton(tr("Apply"), QMessageBox::AcceptRole);
        box->addButton(tr("Keep as it is"), QMessageBox::RejectRole);
        connect(box, &QMessageBox::buttonClicked, this, [this, apply](QAbstractButton* b) {
            if (b == apply) applyRefinement();
            else discardRefinement();
        });
        refineQuestion_ = box;
        box->show();
    });
}

void MainWindow::applyRefinement() {
    if (!pendingRefinement_ || engine_->running()) return;
    auto plan = std::move(pendingRefinement_);
    if (refineQuestion_) refineQuestion_->close();
    setBusy(true);
    pause_->setEnabled(false);
    progress_->setRange(0, 0);
    progress_->setFormat(tr("writing the refinement"));
    auto message = std::make_shared<QString>();
    auto ok = std::make_shared<bool>(true);
    runInBackground(this, [path = database_->text(), plan, message, ok] {
        try {
            db::ObjectDatabase database(path.toStdString(), db::ObjectDatabase::Access::ReadWrite);
            db::applyRefinement(database, *plan);
            *message = MainWindow::tr("refinement applied: %1 object features marked arm").arg(featuresToArm(*plan));
        } catch (const std::exception& e) {
            *message = QString::fromStdString(e.what()), *ok = false;
        }
    }, [this, message, ok] { finishRefinement(*ok, *message); });
}

void MainWindow::discardRefinement() {
    if (!pendingRefinement_) return;
    pendingRefinement_.reset();
    if (refineQuestion_) refineQuestion_->close();
    finishRefinement(false, tr("refinement not applied: the database is unchanged"));
}

void MainWindow::finishRefinement(bool ok, const QString& message) {
    lastMessage_ = message;
    log(message), showStatus(message);
    progress_->setRange(0, 1), progress_->setValue(ok ? 1 : 0);
    progress_->setFormat(ok ? tr("refined") : tr("not refined"));
    setBusy(false);
    refreshDatabase();
    emit sessionEnded(ok);
}

}  // namespace heft::ui
