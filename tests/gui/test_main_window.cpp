// The window runs the engine on its own thread and shows its frames, in 2D and 3D (under Xvfb).
#include "core/db/object_database.h"
#include "hw/settings.h"
#include "../unit/shared_features_fixture.h"
#include "ui/live_engine.h"
#include "ui/aspects_plot.h"
#include "ui/main_window.h"
#include "ui/database_controller.h"
#include "ui/teaching_controller.h"
#include "ui/scene_panel.h"
#include "ui/experiments_controller.h"

#include <nlohmann/json.hpp>
#include "ui/point_cloud_view.h"
#include "ui/rig_panel.h"
#include "ui/stereo_view.h"
#include "ui/user_paths.h"
#include "isolated_home.h"
#include "../support/private_postgres.h"

#include <QAction>
#include <QDialog>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QCheckBox>
#include <QProgressBar>
#include <QSpinBox>
#include <QFile>
#include <QComboBox>
#include <QRegularExpression>
#include <QSettings>
#include <QMessageBox>
#include <QToolBar>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextDocument>
#include <QTextImageFormat>
#include <QSignalSpy>
#include <QtTest/QtTest>

class MainWindowTest : public QObject {
    Q_OBJECT
private slots:
    // Issue 40: file dialogs opened in the working directory; they open beside the database (or
    // test set) they belong to, else in the user's databases folder.
    // Issue 39: the rig panel's path spin boxes are the registry's parameters: its limits, its value.
    void rigPanelSpinsAreTheRegistrysParameters() {
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        auto* speed = window.panels().rig->findChild<QDoubleSpinBox*>("armSpeed");
        auto* side = window.panels().rig->findChild<QDoubleSpinBox*>("pathSide");
        QVERIFY(speed && side);
        const auto& info = settings.registry().info("sim.arm_speed_mps");
        QCOMPARE(speed->minimum(), info.limits.min);
        QCOMPARE(speed->maximum(), info.limits.max);
        speed->setValue(0.25);
        QCOMPARE(settings.registry().get("sim.arm_speed_mps"), std::string("0.25"));
        QCOMPARE(settings.sim.arm_speed_mps, 0.25);
        side->setValue(0.3);
        QCOMPARE(settings.sim.path_side_m, 0.3);
    }

    void fileDialogsOpenBesideTheDatabase() {
        QTemporaryDir dir;
        QCOMPARE(heft::ui::folderBeside(dir.filePath("objects.heftdb")), QDir(dir.path()).absolutePath());
        QCOMPARE(heft::ui::pathBeside(dir.filePath("objects.heftdb"), "manual.heftdb"), QDir(dir.path()).filePath("manual.heftdb"));
        QCOMPARE(heft::ui::folderBeside(dir.filePath("gone/objects.heftdb")), heft::ui::userDatabasesDir());
        QCOMPARE(heft::ui::folderBeside(QString()), heft::ui::userDatabasesDir());
        QVERIFY(heft::ui::folderBeside(QString()) != QDir::currentPath());
    }

    // Issue 40: Refine asks before it moves many features to the arm (it moved 1157 of the cube's
    // without a word), saying per object what would change; nothing is written until the answer,
    // the question is not modal, and "Keep as it is" keeps the database.
    void refineAsksBeforeItRelabelsMany() {
        QTemporaryDir dir;
        const QString path = dir.filePath("shared.heftdb");
        {
            heft::db::ObjectDatabase db(path.toStdString(), heft::db::ObjectDatabase::Access::ReadWrite);
            heft::test::teachObjectsSharingFeatures(db, {"cube", "mug"}, 10, 25);
        }
        auto labelled = [&](const char* object) {
            return heft::test::objectLabelled(heft::db::ObjectDatabase(path.toStdString(), heft::db::ObjectDatabase::Access::ReadOnly), object);
        };
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        window.show();
        window.database()->open(path);
        QSignalSpy proposed(window.refinement(), &heft::ui::RefineController::proposed);
        QSignalSpy ended(&window, &heft::ui::MainWindow::sessionEnded);
        qunsetenv("HEFT_NO_DIALOGS");  // the question as the operator sees it
        window.refineObjects();
        QTRY_COMPARE_WITH_TIMEOUT(proposed.count(), 1, 30000);
        qputenv("HEFT_NO_DIALOGS", "1");
        const QString question = proposed.takeFirst().at(0).toString();
        QVERIFY2(question.contains("move 50 object features") && question.contains("'cube': 35 -> 10 object features (25 to the arm)"),
                 qPrintable(question));
        QVERIFY(window.refinement()->pending());
        QCOMPARE(labelled("cube"), size_t(35));  // nothing written yet
        auto* box = window.findChild<QMessageBox*>("refineQuestion");
        QVERIFY(box && box->isVisible() && !box->isModal() && QApplication::activeModalWidget() == nullptr);
        // "Keep as it is": unchanged.
        for (auto* b : box->buttons())
            if (b->text() == "Keep as it is") b->click();
        QTRY_COMPARE(ended.count(), 1);
        QCOMPARE(ended.takeFirst().at(0).toBool(), false);
        QVERIFY(!window.refinement()->pending());
        QCOMPARE(labelled("cube"), size_t(35));
        // Asked again and applied: written.
        window.refineObjects();
        QTRY_COMPARE_WITH_TIMEOUT(proposed.count(), 1, 30000);
        window.refinement()->apply();
        QTRY_COMPARE_WITH_TIMEOUT(ended.count(), 1, 30000);
        QCOMPARE(ended.takeFirst().at(0).toBool(), true);
        QCOMPARE(labelled("cube"), size_t(10));
        QCOMPARE(labelled("mug"), size_t(10));
        QVERIFY2(window.lastSessionMessage().contains("50 object features marked arm"), qPrintable(window.lastSessionMessage()));
    }

    // Issue 40: at the camera's rate (frames dropped when the engine is late) the numbers add up:
    // processed + dropped is every frame delivered up to the one shown, and the rate shown is the
    // processed one, never above the camera's (it read 23 fps beside a 15 Hz camera).
    void cameraRateCountsAddUp() {
        QTemporaryDir dir;
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        window.show();
        window.database()->pathEdit()->setText(dir.filePath("objects.heftdb"));
        auto* cameraRate = window.findChild<QCheckBox*>("cameraRate");
        QVERIFY(cameraRate);
        cameraRate->setChecked(true);
        QVERIFY(window.setParameter("region.mode=image"));  // slower than the camera: frames drop
        window.teaching()->trainArm();
        const QRegularExpression counts(R"(^frame (\d+) .* (\d+) frames? processed, (\d+) dropped)");
        qint64 first = -1;
        int seen = 0, droppedSeen = 0;
        QElapsedTimer clock;
        clock.start();
        while (seen < 40 && clock.elapsed() < 60000) {
            QTest::qWait(50);
            auto m = counts.match(window.statusText());
            if (!m.hasMatch()) continue;
            const qint64 index = m.captured(1).toLongLong(), processed = m.captured(2).toLongLong(),
                         dropped = m.captured(3).toLongLong();
            if (first < 0) first = index - (processed + dropped - 1);
            QCOMPARE(processed + dropped, index - first + 1);
            droppedSeen = int(dropped), ++seen;
        }
        QVERIFY2(seen >= 10, qPrintable(window.statusText()));
        // One figure for the plan: the Teaching panel's "whole path (N)" is the bar's total, and
        // the session's own (more than the paper's 18 at the camera's rate).
        const auto planned = QRegularExpression(R"(\((\d+)\))").match(window.teaching()->snapshotsSpin()->specialValueText());
        QVERIFY2(planned.hasMatch(), qPrintable(window.teaching()->snapshotsSpin()->specialValueText()));
        QCOMPARE(window.teaching()->progressBar()->maximum(), planned.captured(1).toInt());
        QVERIFY(window.teaching()->progressBar()->maximum() > 18);
        QVERIFY2(window.panels().rig->measuredFps() <= settings.sim.frame_rate_hz * 1.1,
                 qPrintable(QString("%1 fps shown beside a %2 Hz camera (%3 dropped)")
                                .arg(window.panels().rig->measuredFps()).arg(settings.sim.frame_rate_hz).arg(droppedSeen)));
        window.emergencyStop();
        QTRY_VERIFY_WITH_TIMEOUT(!window.engine()->running(), 10000);
    }

    void showsLiveFramesWithFeatures() {
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        window.resize(1280, 520);
        window.show();
        QVERIFY(!window.panels().view->frame());
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() != nullptr, 60000);
        auto frame = window.panels().view->frame();
        QCOMPARE(frame->left.size(), QSize(640, 480));
        QVERIFY(frame->features.size() > 100);
        QImage shot = window.grab().toImage();
        QVERIFY(!shot.isNull());
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().scene->cloud()->pointCount() > 100, 10000);  // the 3D view follows
        window.stop();
        QVERIFY(!window.engine()->running());
    }

    // Issue 42: the window on a lab's server. A PostgreSQL URI opened as the window's database
    // (File > Open server database... does this) trains the arm and teaches into the server, and
    // the object list reads it back; the recent databases keep the URI, enabled.
    void teachesIntoAServerDatabase() {
        std::string error;
        auto pg = heft::test::PrivatePostgres::start(error);
        if (!pg && heft::test::PrivatePostgres::binDir().empty()) QSKIP(qPrintable(QString::fromStdString(error)));
        QVERIFY2(pg, error.c_str());
        const QString uri = QString::fromStdString(pg->createDatabase("from_the_window"));
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        window.show();
        window.database()->open(uri);
        QCOMPARE(window.database()->pathEdit()->text(), uri);
        window.teaching()->snapshotsSpin()->setValue(2);
        QSignalSpy ended(&window, &heft::ui::MainWindow::sessionEnded);
        window.teaching()->trainArm();
        QVERIFY(ended.wait(180000));
        QVERIFY2(ended.takeFirst().at(0).toBool(), qPrintable(window.lastSessionMessage()));
        QVERIFY2(window.database()->objectList()->item(0)->text().startsWith("arm database"), qPrintable(window.database()->objectList()->item(0)->text()));
        window.teaching()->objectEdit()->setText("cube");
        window.teaching()->teachObject();
        QVERIFY(ended.wait(180000));
        QVERIFY2(ended.takeFirst().at(0).toBool(), qPrintable(window.lastSessionMessage()));
        heft::db::ObjectDatabase stored(uri.toStdString(), heft::db::ObjectDatabase::Access::ReadOnly);
        QVERIFY(stored.taught("cube"));
        QVERIFY(stored.info().armFeatures > 0);
        QTRY_VERIFY_WITH_TIMEOUT(window.database()->objectList()->count() >= 2, 10000);
        QCOMPARE(QSettings().value("window/recentDatabases").toStringList().value(0), uri);
    }

    // File: a database opened is the window's and first among the recent ones; Help: the operator
    // guide is built in; the toolbar's Pause says Continue while paused; the space bar stops a
    // running session (and does nothing when none runs).
    void menusGuideAndShortcuts() {
        QTemporaryDir dir;
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QStringList menus;
        for (QAction* a : window.menuBar()->actions()) menus << a->text().remove('&');
        QCOMPARE(menus.first(), QString("File"));
        QCOMPARE(menus.last(), QString("Help"));
        const QString db = dir.filePath("lab.heftdb");
        window.database()->open(db);
        QCOMPARE(window.database()->pathEdit()->text(), db);
        QCOMPARE(QSettings().value("window/recentDatabases").toStringList().value(0), db);
        QCOMPARE(QSettings().value("window/database").toString(), db);

        // The Teaching panel's camera-rate option (the rig in real time, frames dropped and
        // counted) is remembered like the database.
        auto* cameraRate = window.findChild<QCheckBox*>("cameraRate");
        QVERIFY(cameraRate);
        const bool was = cameraRate->isChecked();
        cameraRate->setChecked(!was);
        QCOMPARE(QSettings().value("window/cameraRate").toBool(), !was);
        cameraRate->setChecked(was);
        QCOMPARE(QSettings().value("window/cameraRate").toBool(), was);

        // The teaching motion (sim.motion for the window's sessions) is offered and remembered.
        auto* motion = window.findChild<QComboBox*>("teachingMotion");
        QVERIFY(motion);
        QCOMPARE(motion->count(), 3);
        motion->setCurrentIndex(motion->findData("all-aspect"));
        QCOMPARE(QSettings().value("window/motion").toString(), QString("all-aspect"));
        motion->setCurrentIndex(motion->findData("square"));
        QCOMPARE(QSettings().value("window/motion").toString(), QString("square"));

        // An aspects result is plotted from its typed result: a series per motion and pitch set,
        // and the 60% line; a saved one is read back into the same result.
        {
            namespace hx = heft::hw::experiments;
            hx::AspectsResult result;
            result.options.objects = 1;
            for (const char* motion : {"square", "all-aspect"}) {
                hx::AspectsMotion m;
                m.motion = motion;
                for (double yaw : {0.0, 90.0}) {
                    hx::AspectsView v;
                    v.motion = motion, v.object = "cube 0", v.yaw_deg = yaw, v.detected = yaw == 0 ? 0.9 : 0.7;
                    m.views.push_back(v);
                }
                m.detected = 0.8, m.falseRate = 0.001;
                result.motions.push_back(m);
            }
            window.experiments()->showAspectsPlot(result);
            QVERIFY(window.experiments()->aspectsPlot() && window.experiments()->aspectsPlot()->isVisible());
            QCOMPARE(window.experiments()->aspectsPlot()->seriesCount(), 5);  // two motions x (pitch 0, every pitch), the goal
            QTemporaryDir dir;
            QString saved = dir.filePath("aspects.json");
            QFile f(saved);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(QByteArray::fromStdString(hx::toJson(result).dump(2)));
            f.close();
            result.motions.pop_back();
            window.experiments()->showAspectsPlot(result);
            QCOMPARE(window.experiments()->aspectsPlot()->seriesCount(), 3);
            QVERIFY(window.experiments()->showAspectsPlot(saved));
            QCOMPARE(window.experiments()->aspectsPlot()->seriesCount(), 5);
            QFile other(dir.filePath("table1.json"));
            QVERIFY(other.open(QIODevice::WriteOnly));
            other.write(R"({"rows": []})");
            other.close();
            QVERIFY(!window.experiments()->showAspectsPlot(other.fileName()));
            window.experiments()->aspectsPlot()->close();
        }

        window.showOperatorGuide();
        auto* guide = window.findChild<QDialog*>("operatorGuide");
        QVERIFY(guide);
        auto* text = guide->findChild<QTextBrowser*>();
        QVERIFY(text && text->toPlainText().contains("Train the arm"));
        // Issue 40: its screenshots showed as broken images. Each one loads, fitted to the page.
        int images = 0;
        for (QTextBlock block = text->document()->begin(); block.isValid(); block = block.next())
            for (auto it = block.begin(); !it.atEnd(); ++it) {
                if (!it.fragment().charFormat().isImageFormat()) continue;
                const QTextImageFormat image = it.fragment().charFormat().toImageFormat();
                const QVariant loaded = text->document()->resource(QTextDocument::ImageResource, QUrl(image.name()));
                QVERIFY2(!loaded.value<QImage>().isNull() || !loaded.value<QPixmap>().isNull(), qPrintable(image.name()));
                QVERIFY2(image.width() > 0 && image.width() <= guide->width(), qPrintable(image.name()));
                ++images;
            }
        QVERIFY2(images >= 5, qPrintable(QString::number(images)));
        guide->close();

        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() != nullptr, 60000);
        window.setPaused(true);
        QCOMPARE(window.pauseAction()->text(), QString("Continue"));
        window.setPaused(false);
        QCOMPARE(window.pauseAction()->text(), QString("Pause"));
        window.stop();
        // Issue 40: what the simulated arm holds is said beside the object's name.
        QVERIFY2(window.teaching()->heldObjectLabel()->text().contains("cube"), qPrintable(window.teaching()->heldObjectLabel()->text()));
        QVERIFY(window.setParameter("sim.object=can"));
        QVERIFY2(window.teaching()->heldObjectLabel()->text().contains("can"), qPrintable(window.teaching()->heldObjectLabel()->text()));
        QVERIFY(window.setParameter("sim.object=cube"));

        // Issue 40: a panel closed with its X comes back from View > Panels.
        auto* logDock = window.findChild<QDockWidget*>("dockLog");
        QVERIFY(logDock);
        logDock->close();
        QVERIFY(!logDock->isVisible());
        QAction* reopen = nullptr;
        for (auto* menu : window.menuBar()->findChildren<QMenu*>())
            if (menu->title() == "Panels")
                for (auto* a : menu->actions())
                    if (a->text() == logDock->windowTitle()) reopen = a;
        QVERIFY(reopen);
        reopen->trigger();
        QVERIFY(logDock->isVisible());

        // Issue 40: the stop is no toolbar's, so hiding the toolbars (their context menu) or a
        // restored layout cannot take it away; the session toolbar is not in that menu at all.
        auto* estop = window.findChild<QPushButton*>("emergencyStop");
        QVERIFY(estop);
        auto* sessionBar = window.findChild<QToolBar*>("sessionToolBar");
        QVERIFY(sessionBar && !sessionBar->toggleViewAction()->isVisible());
        for (auto* bar : window.findChildren<QToolBar*>()) bar->hide();
        QVERIFY(estop->isVisible());
        {
            // ... nor a restart with that layout saved: the next window has its stop and its
            // session toolbar.
            QSettings saved;
            saved.setValue("window/state", window.saveState());
            heft::ui::MainWindow restarted(settings);
            restarted.show();
            QVERIFY(QTest::qWaitForWindowExposed(&restarted));
            auto* again = restarted.findChild<QPushButton*>("emergencyStop");
            QVERIFY(again && again->isVisible());
            QVERIFY(restarted.findChild<QToolBar*>("sessionToolBar")->isVisible());
        }
        sessionBar->show();

        // Not running: the space bar types a space, as in any text field.
        window.database()->pathEdit()->setFocus();
        const QString path = window.database()->pathEdit()->text();
        window.database()->pathEdit()->setCursorPosition(int(path.size()));
        QTest::keyClick(window.database()->pathEdit(), Qt::Key_Space);
        QCOMPARE(window.database()->pathEdit()->text(), path + " ");
        window.database()->pathEdit()->setText(path);

        // Running: the space bar stops whatever has the focus (keys go through the application's
        // event filter, so Xvfb's missing window manager and its focus do not matter).
        window.teaching()->trainArm();
        QTRY_VERIFY_WITH_TIMEOUT(window.engine()->running(), 30000);
        QVERIFY(!window.teaching()->objectEdit()->isEnabled());  // the object's name cannot change mid-session
        QTest::keyClick(window.database()->pathEdit(), Qt::Key_Space);
        QTRY_VERIFY_WITH_TIMEOUT(!window.engine()->running(), 10000);
        QCOMPARE(window.database()->pathEdit()->text(), path);  // stopped, not typed
        QVERIFY(window.panels().log->toPlainText().contains("EMERGENCY STOP"));
        QTest::qWait(300);  // a frame the engine had in hand must not hide what happened
        QVERIFY2(window.statusText().contains("Emergency stop"), qPrintable(window.statusText()));

        // A dialog opened during a session is not modal: the stop button behind it works, and
        // Esc inside it stops the session rather than closing it.
        window.teaching()->trainArm();
        QTRY_VERIFY_WITH_TIMEOUT(window.engine()->running(), 30000);
        bool wasModal = true, stoppedBehindIt = false, escStopped = false;
        int ended = 0;
        connect(&window, &heft::ui::MainWindow::sessionEnded, &window, [&] { ++ended; });
        QTimer::singleShot(0, &window, [&] {
            QMessageBox box(QMessageBox::Question, "Heft", "a question during the session", QMessageBox::Yes, &window);
            QTimer::singleShot(200, &box, [&] {
                wasModal = box.isModal() || QApplication::activeModalWidget() == &box;
                QTest::mousePress(estop, Qt::LeftButton);
                stoppedBehindIt = !window.engine()->running();
                QTest::mouseRelease(estop, Qt::LeftButton);
                // Once that session has ended, another; once it runs, Esc in the dialog.
                auto* poll = new QTimer(&box);
                QObject::connect(poll, &QTimer::timeout, &box, [&, poll] {
                    if (ended == 1 && !window.engine()->running()) {
                        window.teaching()->trainArm();
                        ++ended;
                    } else if (ended == 2 && window.engine()->running()) {
                        poll->stop();
                        QTest::keyClick(&box, Qt::Key_Escape);
                        escStopped = !window.engine()->running() && box.isVisible();
                        box.done(0);
                    }
                });
                poll->start(20);
            });
            box.exec();
        });
        QTRY_VERIFY_WITH_TIMEOUT(escStopped || !wasModal || !stoppedBehindIt, 60000);
        QTRY_VERIFY_WITH_TIMEOUT(!window.engine()->running(), 10000);
        QVERIFY(!wasModal);
        QVERIFY(stoppedBehindIt);
        QVERIFY(escStopped);
    }
};

int main(int argc, char** argv) {
    heft::test::IsolatedHome home;
    heft::ui::PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    MainWindowTest t;
    return QTest::qExec(&t, argc, argv);
}
#include "test_main_window.moc"
