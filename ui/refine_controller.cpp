#include "ui/refine_controller.h"

#include "core/db/object_database.h"
#include "core/db/refine_stored.h"
#include "core/error.h"
#include "hw/settings.h"
#include "ui/background.h"

#include <QMessageBox>
#include <QPushButton>
#include <QStringList>

#include <optional>

namespace heft::ui {

namespace {

size_t featuresToArm(const db::RefinementPlan& plan) { return plan.summary.report.marked; }

// "cube 906 -> 448 object features, mug 412 -> 400": what the operator is asked to accept.
QString relabellingText(const db::RefinementPlan& plan) {
    QStringList lines;
    for (const auto& o : plan.perObject)
        if (o.toArm > 0)
            lines << RefineController::tr("'%1': %2 -> %3 object features (%4 to the arm)")
                         .arg(QString::fromStdString(o.object)).arg(o.objectFeatures).arg(o.objectFeatures - o.toArm).arg(o.toArm);
    return lines.join('\n');
}

}  // namespace

RefineController::RefineController(const hw::Settings& settings, QWidget* window)
    : QObject(window), settings_(settings), window_(window) {}

void RefineController::refine(const QString& database, Confirmation confirmation) {
    // A question still open belongs to an older plan.
    pending_.reset();
    if (question_) question_->close();
    database_ = database;
    RefineParams params = settings_.refine;
    params.enabled = true;
    emit started(tr("refining"), tr("refinement started (Stop cancels it: nothing is written)"));
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    cancel_ = cancel;
    auto message = std::make_shared<QString>();
    auto plan = std::make_shared<std::optional<db::RefinementPlan>>();
    auto ok = std::make_shared<bool>(true);
    const bool ask = confirmation == Confirmation::Ask;
    runInBackground(this, [path = database, params, cancel, message, plan, ok, ask] {
        try {
            db::ObjectDatabase database(path.toStdString(), db::ObjectDatabase::Access::ReadWrite);
            *plan = db::planRefinement(database, params);
            if (!*plan) throw Error("refinement compares objects: teach at least two first");
            if (cancel->load()) throw Error("refinement cancelled: the database is unchanged");
            if (!ask || featuresToArm(**plan) <= kAskAbove) db::applyRefinement(database, **plan);
            *message = tr("refinement across %1 objects: %2 snapshot pairs compared, %3 object features marked arm")
                           .arg((*plan)->summary.objects).arg((*plan)->summary.report.compared).arg(featuresToArm(**plan));
        } catch (const std::exception& e) {
            *message = QString::fromStdString(e.what()), *ok = false;
        }
    }, [this, message, plan, ok, ask] {
        cancel_.reset();
        if (!*ok || !ask || featuresToArm(**plan) <= kAskAbove) return emit finished(*ok, *message);
        // Many features would change: the operator decides, and nothing is written until then.
        pending_ = std::make_shared<const db::RefinementPlan>(std::move(**plan));
        askAbout(tr("Refinement would move %1 object features to the arm:\n%2\nApply it?")
                     .arg(featuresToArm(*pending_)).arg(relabellingText(*pending_)));
    });
}

void RefineController::askAbout(const QString& question) {
    emit proposed(question);
    if (qEnvironmentVariableIsSet("HEFT_NO_DIALOGS")) return;
    auto* box = new QMessageBox(QMessageBox::Question, tr("Refine across objects"), question, QMessageBox::NoButton, window_);
    box->setObjectName("refineQuestion");
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setModal(false);
    auto* yes = box->addButton(tr("Apply"), QMessageBox::AcceptRole);
    box->addButton(tr("Keep as it is"), QMessageBox::RejectRole);
    connect(box, &QMessageBox::buttonClicked, this, [this, yes](QAbstractButton* b) {
        if (b == yes) apply();
        else discard();
    });
    question_ = box;
    box->show();
}

void RefineController::apply() {
    if (!pending_ || (mayWrite_ && !mayWrite_())) return;
    auto plan = std::move(pending_);
    if (question_) question_->close();
    emit started(tr("writing the refinement"), QString());
    auto message = std::make_shared<QString>();
    auto ok = std::make_shared<bool>(true);
    runInBackground(this, [path = database_, plan, message, ok] {
        try {
            db::ObjectDatabase database(path.toStdString(), db::ObjectDatabase::Access::ReadWrite);
            db::applyRefinement(database, *plan);
            *message = tr("refinement applied: %1 object features marked arm").arg(featuresToArm(*plan));
        } catch (const std::exception& e) {
            *message = QString::fromStdString(e.what()), *ok = false;
        }
    }, [this, message, ok] { emit finished(*ok, *message); });
}

void RefineController::discard() {
    if (!pending_) return;
    pending_.reset();
    if (question_) question_->close();
    emit finished(false, tr("refinement not applied: the database is unchanged"));
}

void RefineController::cancel() {
    if (cancel_) *cancel_ = true;
}

}  // namespace heft::ui
