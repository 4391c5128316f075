// The operator's teaching workflow through the window's widgets, under Xvfb: train the arm, name
// and teach an object, see it in the database list; the emergency stop stops a running session
// and leaves a valid database.
#include "core/calib/hand_eye_file.h"
#include "core/db/object_database.h"
#include "hw/arm_drivers/network_arm.h"
#include "hw/sim/sim_rig.h"
#include "hw/sim/sim_serve_process.h"
#include "hw/sim/served_truth.h"
#include "hw/session/next_grasp.h"
#include "hw/settings.h"
#include "ui/hand_eye_dialog.h"
#include "ui/live_engine.h"
#include "ui/main_window.h"
#include "ui/database_controller.h"
#include "ui/teaching_controller.h"
#include "ui/scene_panel.h"
#include "ui/experiments_controller.h"
#include "ui/aspects_plot.h"
#include "ui/point_cloud_view.h"
#include "ui/rig_panel.h"
#include "ui/settings_panel.h"
#include "ui/snapshot_review.h"
#include "ui/stereo_view.h"

#include <QAction>
#include <QApplication>
#include <QFileInfo>
#include <QWheelEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QTreeWidget>
#include <QListWidget>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QElapsedTimer>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QComboBox>
#include <QDockWidget>
#include <QTemporaryDir>
#include <QTableWidget>
#include <QDoubleSpinBox>

#include <chrono>
#include <thread>
#include <QtTest/QtTest>

#include <memory>
#include <vector>

using namespace heft;

// How long a press of the emergency stop takes to stop the engine, before the button repaints:
// an application filter installed last sees the press first (the clock starts), and a filter on
// the button itself sees it after every application filter, the window's stop among them, and
// before the button's own handler repaints it (the clock stops, the engine's state is read).
struct PressToStop : QObject {
    PressToStop(QPushButton* button, ui::LiveEngine* engine) : button_(button), engine_(engine) {
        qApp->installEventFilter(this);
        button->installEventFilter(this);
    }
    ~PressToStop() override { qApp->removeEventFilter(this); }
    bool eventFilter(QObject* watched, QEvent* e) override {
        if (e->type() != QEvent::MouseButtonPress || watched != button_) return false;
        if (!clock.isValid()) clock.start();  // the application's filter: first
        else ms = clock.elapsed(), stopped = !engine_->running();  // the button's: after the stop
        return false;
    }
    QPushButton* button_;
    ui::LiveEngine* engine_;
    QElapsedTimer clock;
    qint64 ms = -1;
    bool stopped = false;
};

class TeachingWorkflowTest : public QObject {
    Q_OBJECT
private slots:
    void trainTeachAndBrowse() {
        QTemporaryDir dir;
        hw::Settings settings;
        ui::MainWindow window(settings);
        window.resize(1600, 700);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QString db = dir.filePath("objects.heftdb");
        window.database()->pathEdit()->setText(db);
        window.teaching()->snapshotsSpin()->setValue(3);
        QSignalSpy ended(&window, &ui::MainWindow::sessionEnded);

        // Teaching before the arm is trained is refused with a message.
        window.teaching()->objectEdit()->setText("mug");
        window.teaching()->teachObject();
        QVERIFY(ended.wait(60000));
        QCOMPARE(ended.takeFirst().at(0).toBool(), false);
        QVERIFY2(window.lastSessionMessage().contains("train the arm"), qPrintable(window.lastSessionMessage()));

        auto* train = window.findChild<QPushButton*>();
        QVERIFY(train);
        window.teaching()->trainArm();
        QVERIFY(ended.wait(180000));
        QCOMPARE(ended.takeFirst().at(0).toBool(), true);
        QVERIFY(window.database()->objectList()->item(0)->text().startsWith("arm database"));

        window.teaching()->teachObject();
        // Trails and snapshot markers appear while it runs.
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() && !window.panels().view->frame()->tracks.isEmpty(), 60000);
        {
            // Hovering a trajectory's head describes it; the wheel zooms about the cursor.
            ui::StereoView* view = window.panels().view;
            ui::LiveFramePtr shown = view->frame();
            QPointF at = view->fromLeftImage(shown->tracks.front().head);
            QVERIFY2(view->describeAt(at).startsWith("trajectory"), qPrintable(view->describeAt(at)));
            QPointF before = *view->toLeftImage(at);
            QWheelEvent wheel(at, view->mapToGlobal(at), QPoint(), QPoint(0, 240), Qt::NoButton, Qt::NoModifier,
                              Qt::NoScrollPhase, false);
            QApplication::sendEvent(view, &wheel);
            QVERIFY(view->zoom() > 1.4);
            QVERIFY((*view->toLeftImage(at) - before).manhattanLength() < 0.5);
            view->resetZoom();
            QCOMPARE(view->zoom(), 1.0);
        }
        QVERIFY(ended.wait(180000));
        QCOMPARE(ended.takeFirst().at(0).toBool(), true);
        QVERIFY2(window.lastSessionMessage().contains("3 snapshots"), qPrintable(window.lastSessionMessage()));
        QCOMPARE(window.database()->objectList()->count(), 2);
        QVERIFY(window.database()->objectList()->item(1)->text().startsWith("mug: 3 snapshots"));
        QVERIFY(window.panels().scene->cloud()->pointCount() > 10);
        if (qEnvironmentVariableIsSet("HEFT_GUI_SHOTS"))
            window.grab().save(qEnvironmentVariable("HEFT_GUI_SHOTS") + "/teaching.png");

        db::ObjectDatabase stored(db.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        QVERIFY(stored.taught("mug"));
        QCOMPARE(stored.taughtObjects()[0].snapshots.size(), size_t(3));
        QVERIFY(stored.check().empty());

        // The rig panel followed the arm; the log has the sessions.
        QVERIFY(window.panels().rig->gripperLabel()->text().startsWith("x "));
        QVERIFY(window.panels().log->toPlainText().contains("teaching 'mug' started"));
        // A duplicate name and an empty one are refused at once, before anything runs.
        window.teaching()->teachObject();
        QCOMPARE(ended.count(), 1);
        QCOMPARE(ended.takeFirst().at(0).toBool(), false);
        QVERIFY(!window.engine()->running());
        QVERIFY2(window.lastSessionMessage().contains("already holds an object named 'mug'"),
                 qPrintable(window.lastSessionMessage()));
        window.teaching()->objectEdit()->setText("  ");
        window.teaching()->teachObject();
        QCOMPARE(ended.takeFirst().at(0).toBool(), false);
        QVERIFY(window.lastSessionMessage().contains("Name the object"));

        // The preview with recognition on finds the object the rig holds, by name, with a position.
        window.recognizeAction()->setChecked(true);
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() && !window.panels().view->frame()->detections.isEmpty(), 60000);
        auto detection = window.panels().view->frame()->detections.front();
        QCOMPARE(detection.object, QString("mug"));
        QVERIFY(detection.position_m.z() > 0.4f && detection.position_m.z() < 1.2f);
        // In the arm's base frame too (the rig's world): the held mug is by the gripper.
        QVERIFY(detection.inBase);
        const float fromGripper = (detection.positionBase_m - window.panels().view->frame()->gripper_m).length();
        QVERIFY2(fromGripper < 0.15f, qPrintable(QString("%1 m from the gripper").arg(fromGripper)));
        // Taught by the arm, its model is in the gripper's frame: still held, that frame is the gripper.
        QVERIFY(detection.objectPose);
        const float originFromGripper = (detection.objectOriginBase_m - window.panels().view->frame()->gripper_m).length();
        QVERIFY2(originFromGripper < 0.03f, qPrintable(QString("the object's frame %1 m from the gripper").arg(originFromGripper)));
        if (qEnvironmentVariableIsSet("HEFT_GUI_SHOTS"))
            window.grab().save(qEnvironmentVariable("HEFT_GUI_SHOTS") + "/recognition.png");
        window.stop();

        // The database browser shows a thumbnail; the review panel opened on the new object. A click
        // on a feature changes its label, a snapshot is dropped, Save writes both.
        QVERIFY(!window.database()->objectList()->item(1)->icon().isNull());
        ui::SnapshotReview* review = window.panels().review;
        QCOMPARE(review->object(), QString("mug"));
        QCOMPARE(review->snapshotCount(), 3);
        review->selectSnapshot(0);
        Snapshot first = stored.taughtObjects()[0].snapshots[0];
        QVERIFY(!first.imageJpeg.empty());
        int wasLabel = int(first.features[0].label);
        QPointF featureAt(first.features[0].feature.left.pt.x, first.features[0].feature.left.pt.y);
        QTRY_VERIFY(review->canvas()->isVisible() && review->canvas()->width() > 100);
        QTest::mouseClick(review->canvas(), Qt::LeftButton, {}, review->canvas()->fromImage(featureAt).toPoint());
        QVERIFY(review->labelOf(0) != wasLabel);
        int setLabel = review->labelOf(0);
        review->selectSnapshot(2);
        QTest::mouseClick(review->findChild<QPushButton*>("dropSnapshot"), Qt::LeftButton);
        QCOMPARE(review->pendingChanges(), 2);
        QTest::mouseClick(review->findChild<QPushButton*>("saveReview"), Qt::LeftButton);
        QVERIFY2(review->message().contains("1 label set by hand, 1 snapshot dropped"), qPrintable(review->message()));
        {
            db::ObjectDatabase reviewed(db.toStdString(), db::ObjectDatabase::Access::ReadOnly);
            auto mug = *reviewed.taughtObject("mug");
            QCOMPARE(mug.snapshots.size(), size_t(2));
            QCOMPARE(int(mug.snapshots[0].features[0].label), setLabel);
            QVERIFY(mug.snapshots[0].features[0].operatorSet);
            QVERIFY(reviewed.check().empty());
        }
        QVERIFY(window.database()->objectList()->item(1)->text().startsWith("mug: 2 snapshots"));

        // The object's all-aspect model in the 3D view: every snapshot placed by the gripper pose.
        window.database()->objectList()->setCurrentRow(1);
        QVERIFY2(window.database()->showSelectedModel(), qPrintable(window.lastSessionMessage()));
        QVERIFY(window.panels().scene->cloud()->pointCount() > 10);
        QVERIFY2(window.panels().log->toPlainText().contains("snapshots placed in the object's frame by the gripper pose"),
                 qPrintable(window.panels().log->toPlainText()));
        // The 3D view comes forward with a legend of the model's colours, and the next live frame
        // brings back the rig's scene and legend.
        auto* dock3d = window.findChild<QDockWidget*>("dock3d");
        auto* legend = window.findChild<QLabel*>("legend3d");
        QVERIFY(dock3d && legend);
        QApplication::processEvents();
        QVERIFY(dock3d->isVisible() && !dock3d->visibleRegion().isEmpty());
        QVERIFY2(legend->text().contains("Model of 'mug'"), qPrintable(legend->text()));
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(legend->text().startsWith("Preview"), 30000);
        window.stop();
        QTest::qWait(300);
        ended.clear();  // the preview's end

        // Refinement needs two objects: refused with a message, the database unchanged.
        window.refineObjects();
        QVERIFY(ended.wait(30000));
        QCOMPARE(ended.takeFirst().at(0).toBool(), false);
        QVERIFY2(window.lastSessionMessage().contains("at least two"), qPrintable(window.lastSessionMessage()));

        // The database browser renames (a taken name is refused) and deletes.
        window.database()->objectList()->setCurrentRow(1);
        QVERIFY(window.database()->renameSelected("blue mug"));
        QVERIFY(window.database()->objectList()->item(1)->text().startsWith("blue mug: 2 snapshots"));
        window.database()->objectList()->setCurrentRow(1);
        QVERIFY(window.database()->deleteSelected());
        QCOMPARE(window.database()->objectList()->count(), 1);
        db::ObjectDatabase after(db.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        QVERIFY(after.objects().empty());
        QVERIFY(after.armFeatures());  // the arm database stays

        // An object whose session is stopped early is marked incomplete; Resume teaches more
        // snapshots into it, and its stopped session's snapshots join the object.
        window.teaching()->objectEdit()->setText("bowl");
        window.teaching()->teachObject();
        QTRY_VERIFY_WITH_TIMEOUT(window.teaching()->progressBar()->value() >= 1, 120000);
        // The status bar counts the frames the engine processed and dropped.
        QTRY_VERIFY2_WITH_TIMEOUT(window.statusText().contains(" processed, 0 dropped"), qPrintable(window.statusText()), 5000);
        {
            // The emergency stop while an object is taught: the window's state changes within
            // 100 ms of the click (on the GUI thread), then the engine stops the session and the arm.
            // It acts on the press, before the button repaints (which on Xvfb's software GL
            // composes the whole window with the 3D view): PressToStop times exactly that.
            auto* estop = window.findChild<QPushButton*>("emergencyStop");
            {
                PressToStop timing(estop, window.engine());
                QTest::mousePress(estop, Qt::LeftButton);
                QVERIFY(timing.stopped);
                QVERIFY2(timing.ms >= 0 && timing.ms < 100, qPrintable(QString("the emergency stop took %1 ms").arg(timing.ms)));
            }
            QTest::mouseRelease(estop, Qt::LeftButton);
            QVERIFY(window.statusText().contains("Emergency stop"));
            QVERIFY(window.findChild<QPushButton*>("resumeObject"));
        }
        QVERIFY(ended.wait(30000));
        QVERIFY(!window.engine()->running());
        ended.clear();
        auto bowlItems = window.database()->objectList()->findItems("bowl:", Qt::MatchStartsWith);
        QCOMPARE(bowlItems.size(), 1);
        QVERIFY2(bowlItems.front()->text().contains("incomplete"), qPrintable(bowlItems.front()->text()));
        int stoppedWith = 0;
        for (const auto& session : db::ObjectDatabase(db.toStdString(), db::ObjectDatabase::Access::ReadOnly).sessions(true))
            if (session.object == "bowl") stoppedWith += int(session.snapshots.size());
        QVERIFY(stoppedWith >= 1);
        auto* resume = window.findChild<QPushButton*>("resumeObject");
        QVERIFY(resume);
        window.database()->objectList()->setCurrentRow(0);  // the arm database: nothing to resume
        QVERIFY(!resume->isEnabled());
        window.database()->objectList()->setCurrentItem(bowlItems.front());
        QVERIFY(resume->isEnabled());
        QTest::mouseClick(resume, Qt::LeftButton);
        QVERIFY(ended.wait(180000));
        QVERIFY2(ended.takeFirst().at(0).toBool(), qPrintable(window.lastSessionMessage()));
        {
            db::ObjectDatabase resumed(db.toStdString(), db::ObjectDatabase::Access::ReadOnly);
            QVERIFY(resumed.taught("bowl"));
            auto bowl = resumed.taughtObject("bowl");
            QVERIFY(bowl);
            QCOMPARE(int(bowl->snapshots.size()), stoppedWith + 3);
            QVERIFY(resumed.check().empty());
        }
        QVERIFY(!window.database()->objectList()->findItems("bowl:", Qt::MatchStartsWith).front()->text().contains("incomplete"));
        QVERIFY(window.panels().log->toPlainText().contains("resuming 'bowl'"));
        // It went on along the square from where the stop left it, and the bar counted the object's total.
        QVERIFY2(window.panels().log->toPlainText().contains("goes on along the square from"), qPrintable(window.panels().log->toPlainText()));
        QCOMPARE(window.teaching()->progressBar()->maximum(), stoppedWith + 3);
        QCOMPARE(window.teaching()->progressBar()->value(), stoppedWith + 3);
        // Taught now: the same button teaches it again in another grasp.
        window.database()->objectList()->setCurrentItem(window.database()->objectList()->findItems("bowl:", Qt::MatchStartsWith).front());
        QCOMPARE(resume->text(), QString("Add a grasp"));
        QVERIFY(resume->isEnabled());
        QVERIFY(!window.database()->objectList()->findItems("bowl:", Qt::MatchStartsWith).front()->icon().isNull());  // its thumbnail
        // Its sessions so far held it at 0 degrees: the rig grips it a quarter turn round next,
        // and the session records the grasp it ran with.
        QTest::mouseClick(resume, Qt::LeftButton);
        QVERIFY(ended.wait(180000));
        QVERIFY2(ended.takeFirst().at(0).toBool(), qPrintable(window.lastSessionMessage()));
        QVERIFY2(window.panels().log->toPlainText().contains("this session grips it turned by 90 deg"),
                 qPrintable(window.panels().log->toPlainText()));
        {
            db::ObjectDatabase grasped(db.toStdString(), db::ObjectDatabase::Access::ReadOnly);
            auto sessions = grasped.sessions(false);
            QVERIFY(sessions.back().object == "bowl" && sessions.back().complete());
            QVERIFY2(sessions.back().parameters.find("\"sim.grasp_yaw_deg\":\"90\"") != std::string::npos,
                     sessions.back().parameters.c_str());
            auto next = hw::nextAllSidesGrasp(settings.sim, grasped, "bowl");
            QVERIFY(next && next->yaw_deg == 180.0 && next->pitch_deg == 0.0);
            QVERIFY(grasped.check().empty());
        }
        // What the grasp became in the object's model, and why: registered or kept apart, with the counts.
        const QRegularExpression graspNote(R"(its model: grasp 2 \(session \d+\) (registered to the grasps before it by \d+ of its \d+ shared points|kept apart: \d+ .*\d+ needed))");
        QVERIFY2(graspNote.match(window.panels().log->toPlainText()).hasMatch(), qPrintable(window.panels().log->toPlainText()));
        QCOMPARE(settings.sim.grasp_yaw_deg, 0.0);  // the window's settings are untouched
    }

    void settingsPanelRefusesBadValues() {
        hw::Settings settings;
        ui::MainWindow window(settings);
        QTreeWidget* tree = window.panels().settings->tree();
        QTreeWidgetItem* ratio = nullptr;
        for (int g = 0; g < tree->topLevelItemCount(); ++g)
            for (int i = 0; i < tree->topLevelItem(g)->childCount(); ++i)
                if (tree->topLevelItem(g)->child(i)->data(0, Qt::UserRole).toString() == "arm.ratio")
                    ratio = tree->topLevelItem(g)->child(i);
        QVERIFY(ratio);
        QCOMPARE(ratio->text(2), QString("1"));
        ratio->setText(1, "0.7");
        QCOMPARE(settings.arm.ratio, 0.7);
        QSignalSpy refused(window.panels().settings, &ui::SettingsPanel::refused);
        ratio->setText(1, "lots");
        QCOMPARE(refused.count(), 1);
        QCOMPARE(ratio->text(1), QString("0.7"));  // reverted
        QCOMPARE(settings.arm.ratio, 0.7);
        // Outside a range or the choices: refused with the registry's message, the previous valid
        // value kept, nothing written to the settings file.
        auto item = [&](const QString& name) -> QTreeWidgetItem* {
            for (int g = 0; g < tree->topLevelItemCount(); ++g)
                for (int i = 0; i < tree->topLevelItem(g)->childCount(); ++i)
                    if (tree->topLevelItem(g)->child(i)->data(0, Qt::UserRole).toString() == name)
                        return tree->topLevelItem(g)->child(i);
            return nullptr;
        };
        const std::pair<const char*, const char*> bad[] = {{"sim.object", "banana"},
                                                           {"sim.width", "-5"},
                                                           {"arm.ratio", "5"},
                                                           {"recog.size_check", "bogus"},
                                                           {"stereo.min_disparity_px", "300"}};  // above the maximum
        for (const auto& [name, value] : bad) {
            QTreeWidgetItem* it = item(name);
            QVERIFY2(it, name);
            QString before = it->text(1);
            QVariant stored = QSettings().value(QString("parameters/") + name);
            int count = refused.count();
            it->setText(1, value);
            QCOMPARE(refused.count(), count + 1);
            QVERIFY2(refused.last().at(0).toString().contains(name), qPrintable(refused.last().at(0).toString()));
            QCOMPARE(it->text(1), before);
            QCOMPARE(QString::fromStdString(settings.registry().get(name)), before);
            QCOMPARE(QSettings().value(QString("parameters/") + name), stored);
        }
        QCOMPARE(settings.sim.object, std::string("cube"));
        QCOMPARE(settings.sim.width, 640);

        // Through the editors themselves (issue 40): what is typed reaches the registry as typed.
        // Spin boxes turned -100 into 0 or 100 and 1.5 into 1 without a word.
        window.show();
        const std::pair<const char*, const char*> typed[] = {
            {"sift.max_features", "-100"}, {"stereo.uniqueness_ratio", "1.5"}, {"stereo.max_depth_m", "-2"}};
        for (const auto& [name, text] : typed) {
            QTreeWidgetItem* it = item(name);
            QVERIFY2(it, name);
            const QString before = it->text(1);
            const int count = refused.count();
            tree->scrollToItem(it);
            tree->editItem(it, 1);
            auto* edit = qobject_cast<QLineEdit*>(tree->indexWidget(tree->indexFromItem(it, 1)));
            QVERIFY2(edit, name);
            QVERIFY2(!edit->placeholderText().isEmpty(), name);  // the allowed range as the field's hint
            edit->selectAll();
            QTest::keyClicks(edit, text);
            QTest::keyClick(edit, Qt::Key_Return);
            QTRY_COMPARE(refused.count(), count + 1);
            QVERIFY2(refused.last().at(0).toString().contains("must be"), qPrintable(refused.last().at(0).toString()));
            QCOMPARE(it->text(1), before);
            QCOMPARE(QString::fromStdString(settings.registry().get(name)), before);
        }
        // A choice box is as wide as its longest choice, whatever the column's width.
        QTreeWidgetItem* mode = item("stereo.mode");
        tree->setColumnWidth(1, 30);
        tree->scrollToItem(mode);
        tree->editItem(mode, 1);
        auto* box = qobject_cast<QComboBox*>(tree->indexWidget(tree->indexFromItem(mode, 1)));
        QVERIFY(box);
        QVERIFY2(box->width() >= box->sizeHint().width(), qPrintable(QString::number(box->width())));
    }

    void emergencyStopStopsASession() {
        QTemporaryDir dir;
        hw::Settings settings;
        ui::MainWindow window(settings);
        window.show();
        window.database()->pathEdit()->setText(dir.filePath("objects.heftdb"));
        window.teaching()->trainArm();  // the whole square
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() != nullptr, 60000);
        auto* estop = window.findChild<QPushButton*>("emergencyStop");
        QVERIFY(estop && estop->isVisible() && estop->isEnabled());
        // Pause holds the session (no frames taken, the arm holds); resume goes on.
        window.pauseAction()->trigger();
        QVERIFY(window.engine()->paused());
        QTest::qWait(300);
        qint64 held = window.engine()->framesProcessed();
        QTest::qWait(800);
        QVERIFY(window.engine()->framesProcessed() <= held + 1);
        window.pauseAction()->trigger();
        QVERIFY(!window.engine()->paused());
        QTRY_VERIFY_WITH_TIMEOUT(window.engine()->framesProcessed() > held + 1, 30000);
        auto storedSnapshots = [&] {
            size_t n = 0;
            for (const auto& session : db::ObjectDatabase(dir.filePath("objects.heftdb").toStdString(),
                                                          db::ObjectDatabase::Access::ReadOnly).sessions(true))
                n += session.snapshots.size();
            return n;
        };
        size_t storedAtClick = 0;
        {
            // Both cores busy with another process, as on an operator's loaded machine (issue 40).
            std::vector<std::unique_ptr<QProcess>> load;
            for (int i = 0; i < 2; ++i) {
                load.push_back(std::make_unique<QProcess>());
                load.back()->start("sh", {"-c", "while :; do :; done"});
                QVERIFY(load.back()->waitForStarted(5000));
            }
            QTest::qWait(300);
            PressToStop timing(estop, window.engine());
            QTest::mousePress(estop, Qt::LeftButton);  // the stop acts on the press
            storedAtClick = storedSnapshots();
            for (auto& p : load) p->kill(), p->waitForFinished(5000);
            QVERIFY2(timing.stopped, "the engine still ran when the press reached the button");
            QVERIFY2(timing.ms >= 0 && timing.ms < 100, qPrintable(QString("the emergency stop took %1 ms").arg(timing.ms)));
        }
        QTest::mouseRelease(estop, Qt::LeftButton);
        QVERIFY(!window.engine()->running());
        QVERIFY(window.statusText().contains("Emergency stop"));
        QTRY_VERIFY_WITH_TIMEOUT(window.lastSessionMessage().contains("stopped"), 10000);  // the engine stopped too
        // The simulated arm itself reports it stopped, and nothing was stored after the click.
        QVERIFY2(window.lastSessionMessage().contains("the simulated arm reports it stopped"), qPrintable(window.lastSessionMessage()));
        QCOMPARE(storedSnapshots(), storedAtClick);
        db::ObjectDatabase stored(dir.filePath("objects.heftdb").toStdString(), db::ObjectDatabase::Access::ReadOnly);
        QVERIFY(stored.check().empty());
        QVERIFY(!stored.armFeatures());  // the interrupted training is not the arm database
    }

    // A live session from the window (issue 37): the camera and arm panels on `heft sim-serve` (its
    // own process), Train the arm; the emergency stop stops the served arm, as the arm itself
    // reports to another client watching it, within 100 ms of the press.
    void liveSessionOnTheNetworkRigStopsTheServedArm() {
        QTemporaryDir dir;
        // The hand-eye file from the simulator's truth (the calibration command is tested on its own).
        auto truthRig = hw::sim::makeSimRig(hw::sim::SimParams{});
        HandEyeResult truth;
        truth.baseFromCamera = truthRig->baseFromCamera();
        saveHandEye(handEyeFileFor(truth, truthRig->calibration(), "simulated arm", "sim-serve"), dir.filePath("he.yml").toStdString());
        hw::sim::SimServeProcess served(HEFT_EXECUTABLE, dir.filePath("serve").toStdString(), {"--set", "sim.object=none"});
        hw::Settings settings;
        ui::MainWindow window(settings);
        window.show();
        window.database()->pathEdit()->setText(dir.filePath("objects.heftdb"));
        QVERIFY(window.panels().rig->loadCalibration(QString::fromStdString(served.calib)));
        window.panels().rig->setSourceSpec(QString::fromStdString(served.camera));
        auto* driver = window.panels().rig->findChild<QLineEdit*>("armDriver");
        QVERIFY(driver);
        driver->setText(QString::fromStdString(served.arm));
        window.panels().rig->setHandEyeFile(dir.filePath("he.yml"));
        window.teaching()->trainArm();
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() != nullptr, 60000);
        // Connected after the session's own connection, this client observes the served arm.
        std::unique_ptr<hw::Arm> observer = hw::connectArm(served.arm, settings.driver);
        QTRY_VERIFY_WITH_TIMEOUT(observer->state().moving, 30000);
        QTest::qWait(500);
        auto* estop = window.findChild<QPushButton*>("emergencyStop");
        QVERIFY(estop && estop->isVisible() && estop->isEnabled());
        QElapsedTimer clock;
        clock.start();
        QTest::mousePress(estop, Qt::LeftButton);
        while (observer->state().moving && clock.elapsed() < 3000) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        const qint64 ms = clock.elapsed();
        QTest::mouseRelease(estop, Qt::LeftButton);
        QVERIFY2(!observer->state().moving, "the served arm still moves");
        qInfo("the served arm reported it stopped %lld ms after the press", static_cast<long long>(ms));
        QVERIFY2(ms < 100, qPrintable(QString("the served arm reported it stopped %1 ms after the press").arg(ms)));
        QTRY_VERIFY_WITH_TIMEOUT(window.lastSessionMessage().contains("stopped"), 15000);
        QVERIFY2(window.lastSessionMessage().contains("reports it stopped"), qPrintable(window.lastSessionMessage()));
        QVERIFY2(served.log().find("stop from client") != std::string::npos, served.log().c_str());
    }

    // Tools > Hand-eye calibration on the network rig (sim-serve, the board in its gripper): filled
    // in from the panels, the poses' progress and the board seen as it runs, a residual per pose,
    // the result within 2 mm and 0.3 deg of the served rig's truth, saved as the rig panel's file.
    void handEyeDialogCalibratesOnTheNetworkRig() {
        QTemporaryDir dir;
        hw::sim::SimServeProcess served(HEFT_EXECUTABLE, dir.filePath("serve").toStdString(), {"--set", "sim.object=board"});
        hw::Settings settings;
        ui::MainWindow window(settings);
        window.show();
        QVERIFY(window.panels().rig->loadCalibration(QString::fromStdString(served.calib)));
        window.panels().rig->setSourceSpec(QString::fromStdString(served.camera));
        auto* driver = window.panels().rig->findChild<QLineEdit*>("armDriver");
        QVERIFY(driver);
        driver->setText(QString::fromStdString(served.arm));
        ui::HandEyeDialog* dialog = window.showHandEyeCalibration();
        QVERIFY(dialog);
        dialog->show();
        QCOMPARE(dialog->findChild<QLineEdit*>("handEyeArm")->text(), QString::fromStdString(served.arm));
        QCOMPARE(dialog->findChild<QLineEdit*>("handEyeCamera")->text(), QString::fromStdString(served.camera));
        QCOMPARE(dialog->findChild<QLineEdit*>("handEyeCalibration")->text(), QString::fromStdString(served.calib));
        // A malformed field is named, and nothing moves.
        dialog->findChild<QLineEdit*>("handEyeCentre")->setText("0,-0.35");
        QVERIFY(!dialog->start());
        QVERIFY2(dialog->message().contains("Centre"), qPrintable(dialog->message()));
        dialog->findChild<QLineEdit*>("handEyeCentre")->setText("0,-0.35,0.33");
        dialog->findChild<QSpinBox*>("handEyePoses")->setValue(8);
        dialog->findChild<QDoubleSpinBox*>("handEyeSettle")->setValue(0.6);
        QSignalSpy finished(dialog, &ui::HandEyeDialog::finished);
        QVERIFY2(dialog->start(), qPrintable(dialog->message()));
        auto* progress = dialog->findChild<QProgressBar*>("handEyeProgress");
        auto* board = dialog->findChild<QLabel*>("handEyeBoard");
        QTRY_VERIFY_WITH_TIMEOUT(progress->value() >= 1, 60000);
        QVERIFY2(!board->pixmap().isNull(), "the board seen is shown as the poses are taken");
        QVERIFY2(board->toolTip().contains("the board seen"), qPrintable(board->toolTip()));
        QVERIFY(finished.wait(180000));
        QVERIFY2(finished.takeFirst().at(0).toBool(), qPrintable(dialog->message() + " " + dialog->summary()));
        QCOMPARE(progress->value(), 8);
        auto* table = dialog->findChild<QTableWidget*>("handEyeResiduals");
        QCOMPARE(table->rowCount(), 8);
        QVERIFY(dialog->summary().contains("median residual"));
        auto truth = hw::sim::servedTruth(served.truth);
        QVERIFY(truth);
        QVERIFY(dialog->result());
        const double mm = translationError_mm(dialog->result()->baseFromCamera, truth->baseFromCamera);
        const double deg = rotationError_deg(dialog->result()->baseFromCamera, truth->baseFromCamera);
        qInfo("hand-eye from the window: %.2f mm, %.3f deg from the truth", mm, deg);
        QVERIFY2(mm < 2.0 && deg < 0.3, qPrintable(QString("%1 mm, %2 deg").arg(mm).arg(deg)));
        const QString file = dir.filePath("hand_eye.yml");
        QVERIFY2(dialog->saveTo(file), qPrintable(dialog->message()));
        QCOMPARE(window.panels().rig->handEyeFile(), file);
        QVERIFY(loadHandEye(file.toStdString()).posesUsed >= 5);
        QVERIFY2(window.panels().log->toPlainText().contains("hand-eye file"), qPrintable(window.panels().log->toPlainText()));
    }

    // An experiment from the Experiments menu runs the library's function on a worker thread: its
    // progress drives the bar, its typed result lands in the log and (aspects) in the plot; Stop
    // cancels another one within a frame or a step and leaves no result file.
    void experimentFromTheWindow() {
        namespace hx = heft::hw::experiments;
        QTemporaryDir dir;
        hw::Settings settings;
        ui::MainWindow window(settings);
        window.show();
        QSignalSpy ended(&window, &ui::MainWindow::sessionEnded);
        QString out = dir.filePath("table1.json");
        hx::PaperTableOptions table;
        table.objects = 2, table.snapshots = 3;
        window.runExperiment(table, out);
        QTRY_VERIFY_WITH_TIMEOUT(window.teaching()->progressBar()->maximum() > 0 && window.teaching()->progressBar()->value() > 0, 120000);
        QVERIFY(ended.wait(300000));
        QVERIFY2(ended.takeFirst().at(0).toBool(), qPrintable(window.lastSessionMessage()));
        QVERIFY(QFileInfo::exists(out));
        QVERIFY2(window.panels().log->toPlainText().contains("baseline: true arm"), qPrintable(window.panels().log->toPlainText()));
        const auto* tables = std::get_if<hx::PaperTableResult>(&window.experiments()->runner()->lastResult());
        QVERIFY(tables && tables->rows.size() == 1 && tables->sessions.size() == 2);

        // Aspects, small: one cube, the square, two level views; the plot is of the typed result.
        settings.registry().setAssignment("sim.arm_speed_mps=0.25");
        hx::AspectsOptions aspects;
        aspects.objects = 1, aspects.yawStep_deg = 180, aspects.pitches_deg = {0}, aspects.motions = {"square"};
        window.runExperiment(aspects, dir.filePath("aspects.json"));
        QVERIFY(ended.wait(300000));
        QVERIFY2(ended.takeFirst().at(0).toBool(), qPrintable(window.lastSessionMessage()));
        const auto* result = std::get_if<hx::AspectsResult>(&window.experiments()->runner()->lastResult());
        QVERIFY(result && result->motions.size() == 1 && result->motions[0].views.size() == 2);
        QVERIFY(window.experiments()->aspectsPlot() && window.experiments()->aspectsPlot()->isVisible());
        QCOMPARE(window.experiments()->aspectsPlot()->seriesCount(), 3);  // the square at pitch 0, every pitch; the goal
        window.experiments()->aspectsPlot()->close();

        QString cancelled = dir.filePath("fig8.json");
        hx::Fig8Options fig8;
        fig8.objects = 2;
        window.runExperiment(fig8, cancelled);
        QTest::qWait(500);
        window.stop();
        QVERIFY(ended.wait(30000));
        QCOMPARE(ended.takeFirst().at(0).toBool(), false);
        QVERIFY(window.lastSessionMessage().contains("cancelled"));
        QVERIFY(!QFileInfo::exists(cancelled));
    }

    // The camera panel loads a calibration for the simulated rig, or says why not and keeps its own.
    void cameraPanelLoadsCalibration() {
        hw::Settings settings;
        ui::MainWindow window(settings);
        double focal = settings.sim.focal_px;
        QVERIFY(!window.panels().rig->loadCalibration("/nonexistent/calib.yml"));
        QVERIFY2(window.panels().rig->message().contains("/nonexistent/calib.yml"), qPrintable(window.panels().rig->message()));
        QCOMPARE(settings.sim.focal_px, focal);
        QVERIFY(window.statusLabel()->text().contains("did not load"));
        QString calib = QString(HEFT_SHARED_DATA) + "/stereo/middlebury-motorcycle/calib.txt";
        if (!QFileInfo::exists(calib)) QSKIP("../shared/data/stereo/middlebury-motorcycle is absent");
        QVERIFY2(window.panels().rig->loadCalibration(calib), qPrintable(window.panels().rig->message()));
        QCOMPARE(settings.sim.focal_px, 994.978);  // the file's
        QCOMPARE(settings.sim.width, 741);
        QVERIFY(window.panels().rig->calibrationLabel()->text().contains("calib.txt"));
    }
};

int main(int argc, char** argv) {
    qputenv("HEFT_NO_DIALOGS", "1");
    QTemporaryDir config;  // QSettings of the test stay out of the user's
    qputenv("XDG_CONFIG_HOME", config.path().toUtf8());
    heft::ui::PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    TeachingWorkflowTest t;
    return QTest::qExec(&t, argc, argv);
}
#include "test_teaching_workflow.moc"
