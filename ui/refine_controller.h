#pragma once
// The window's Refine (paper 1, 3.6): cross-object refinement of a database planned on a worker
// thread, asked about when it would move more than kAskAbove object features to the arm (a
// question beside the window, not modal: the emergency stop stays usable), and written in one
// transaction. The window wires its progress bar, log and busy state to the signals.
#include <QObject>
#include <QPointer>
#include <QString>

#include <atomic>
#include <functional>
#include <memory>

class QMessageBox;
class QWidget;

namespace heft::hw { struct Settings; }
namespace heft::db { struct RefinementPlan; }

namespace heft::ui {

class RefineController : public QObject {
    Q_OBJECT
public:
    enum class Confirmation { Ask, Unattended };  // Unattended: a script has said yes already
    static constexpr size_t kAskAbove = 20;         // object features refinement moves without asking
    RefineController(const hw::Settings& settings, QWidget* window);
    // Plans the refinement of `database`; writes it at once unless it asks first (proposed()).
    void refine(const QString& database, Confirmation confirmation = Confirmation::Ask);
    void apply();    // writes what was planned (not while mayWrite says no: a session writes)
    void setMayWrite(std::function<bool()> mayWrite) { mayWrite_ = std::move(mayWrite); }
    void discard();  // keeps the database as it is
    void cancel();   // a running plan is dropped, nothing written
    bool pending() const { return bool(pending_); }

signals:
    void started(const QString& progressFormat, const QString& line);
    void proposed(const QString& question);  // waits for apply() or discard(); the window is not busy meanwhile
    void finished(bool ok, const QString& message);

private:
    void askAbout(const QString& question);
    const hw::Settings& settings_;
    QWidget* window_;
    QString database_;
    std::shared_ptr<std::atomic<bool>> cancel_;
    std::shared_ptr<const db::RefinementPlan> pending_;
    QPointer<QMessageBox> question_;
    std::function<bool()> mayWrite_;
};

}  // namespace heft::ui
