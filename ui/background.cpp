#include "ui/background.h"

#include <QCoreApplication>
#include <QPointer>
#include <QThread>

namespace heft::ui {

void runInBackground(QObject* owner, std::function<void()> work, std::function<void()> done) {
    QPointer<QObject> guard(owner);
    QThread* worker = QThread::create([guard, work = std::move(work), done = std::move(done)] {
        work();
        QMetaObject::invokeMethod(qApp, [guard, done] {
            if (guard) done();
        }, Qt::QueuedConnection);
    });
    QObject::connect(worker, &QThread::finished, worker, &QObject::deleteLater);
    worker->start();
}

}  // namespace heft::ui
