// The window's Refine (ui/refine_controller.h) wired to its progress bar, log and busy state.
#include "ui/main_window.h"

#include "ui/live_engine.h"
#include "ui/database_controller.h"
#include "ui/refine_controller.h"
#include "ui/teaching_controller.h"

#include <QAction>
#include <QLineEdit>
#include <QProgressBar>

namespace heft::ui {

void MainWindow::connectRefinement() {
    refinement_ = new RefineController(settings_, this);
    refinement_->setMayWrite([this] { return !engine_->running(); });
    connect(refinement_, &RefineController::started, this, [this](const QString& format, const QString& line) {
        setBusy(true);
        pause_->setEnabled(false);  // nothing to hold: refinement runs to its end or is cancelled
        teaching_->progressBar()->setRange(0, 0);  // busy: refinement reports no steps
        teaching_->progressBar()->setFormat(format);
        if (!line.isEmpty()) log(line);
    });
    connect(refinement_, &RefineController::proposed, this, [this](const QString& question) {
        setBusy(false);
        teaching_->progressBar()->setRange(0, 1), teaching_->progressBar()->setValue(0);
        teaching_->progressBar()->setFormat(tr("refinement waits for your answer"));
        log(question.simplified()), showStatus(tr("Refinement waits for your answer (Apply or Keep as it is)"));
    });
    connect(refinement_, &RefineController::finished, this, [this](bool ok, const QString& message) {
        lastMessage_ = message;
        log(message), showStatus(message);
        teaching_->progressBar()->setRange(0, 1), teaching_->progressBar()->setValue(ok ? 1 : 0);
        teaching_->progressBar()->setFormat(ok ? tr("refined") : tr("not refined"));
        setBusy(false);
        database_->refresh();
        emit sessionEnded(ok);
    });
}

void MainWindow::refineObjects(RefineController::Confirmation confirmation) {
    if (!engine_->running()) refinement_->refine(database_->path(), confirmation);
}

}  // namespace heft::ui
