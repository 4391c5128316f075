// The window's Refine (ui/refine_controller.h) wired to its progress bar, log and busy state.
#include "ui/main_window.h"

#include "ui/live_engine.h"
#include "ui/refine_controller.h"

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
        progress_->setRange(0, 0);  // busy: refinement reports no steps
        progress_->setFormat(format);
        if (!line.isEmpty()) log(line);
    });
    connect(refinement_, &RefineController::proposed, this, [this](const QString& question) {
        setBusy(false);
        progress_->setRange(0, 1), progress_->setValue(0);
        progress_->setFormat(tr("refinement waits for your answer"));
        log(question.simplified()), showStatus(tr("Refinement waits for your answer (Apply or Keep as it is)"));
    });
    connect(refinement_, &RefineController::finished, this, [this](bool ok, const QString& message) {
        lastMessage_ = message;
        log(message), showStatus(message);
        progress_->setRange(0, 1), progress_->setValue(ok ? 1 : 0);
        progress_->setFormat(ok ? tr("refined") : tr("not refined"));
        setBusy(false);
        refreshDatabase();
        emit sessionEnded(ok);
    });
}

void MainWindow::refineObjects(RefineController::Confirmation confirmation) {
    if (!engine_->running()) refinement_->refine(database_->text(), confirmation);
}

}  // namespace heft::ui
