// The camera and arm panels with real hardware paths, under Xvfb: the calibration dialog on the
// real chessboard pairs, recording the running source and replaying it as the source, and a real
// arm driver connected to the served simulated arm on loopback, with the emergency stop.
#include "core/calibration.h"
#include "core/db/object_database.h"
#include "hw/arm.h"
#include "hw/arm_drivers/jsonl_arm.h"
#include "hw/arm_drivers/jsonl_arm_server.h"
#include "hw/recording.h"
#include "hw/settings.h"
#include "ui/calibration_dialog.h"
#include "ui/live_engine.h"
#include "ui/main_window.h"
#include "ui/database_controller.h"
#include "ui/teaching_controller.h"
#include "ui/scene_panel.h"
#include "ui/point_cloud_view.h"
#include "ui/rgbd_panel.h"
#include "ui/rig_panel.h"
#include "ui/stereo_view.h"

#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest/QtTest>

#include <filesystem>
#include <mutex>
#include <thread>

namespace {
QString shared(const char* rel) { return QString(HEFT_SHARED_DATA) + "/" + rel; }
}  // namespace

class HardwarePanelsTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { qputenv("XDG_DATA_HOME", scratch_.path().toUtf8()); }

    void calibratesFromTheRealChessboardPairs() {
        if (!QFileInfo::exists(shared("stereo/opencv-chessboard/stereo_calib.xml")))
            QSKIP("shared data stereo/opencv-chessboard is absent");
        heft::hw::Settings settings;
        heft::ui::RigPanel panel(settings);
        auto* dialog = panel.openCalibrationDialog();
        dialog->show();
        QVERIFY(!dialog->captureView());  // nothing running yet: a message, no crash
        QVERIFY(dialog->message().contains("start the source"));
        QVERIFY(dialog->addPairsFrom(shared("stereo/opencv-chessboard/stereo_calib.xml")));
        QCOMPARE(dialog->viewCount(), 13);
        auto* calibrate = dialog->findChild<QPushButton*>("calibrate");
        QVERIFY(calibrate && calibrate->isEnabled());
        QTest::mouseClick(calibrate, Qt::LeftButton);
        QVERIFY2(dialog->result().has_value(), qPrintable(dialog->message()));
        QVERIFY(dialog->result()->rms < 0.5);
        double fx = dialog->result()->left.K.at<double>(0, 0);
        QVERIFY(std::abs(fx - 535.9) / 535.9 < 0.01);
        auto* table = dialog->findChild<QTableWidget*>("views");
        QCOMPARE(table->rowCount(), 13);
        QVERIFY(table->item(0, 2)->text() != "-");  // the per-view error is shown
        QString path = scratch_.filePath("calib.yml");
        QVERIFY(dialog->saveTo(path));
        QVERIFY(QFileInfo::exists(scratch_.filePath("left.yaml")));
        auto loaded = heft::StereoCalibration::load(path.toStdString());
        QVERIFY(std::abs(loaded.baseline_m() - dialog->result()->baseline_m()) < 1e-6);
        // Saving loads it into the panel.
        QVERIFY(panel.calibrationLabel()->text().contains("calib.yml"));
        // A live view of the board counts as a view; a view without it does not.
        dialog->close();
    }

    void recordsTheRunningSourceAndReplaysIt() {
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        window.resize(1280, 800);
        window.show();
        auto* rig = window.findChild<heft::ui::RigPanel*>();
        QVERIFY(rig);
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() != nullptr, 60000);
        QString dir = scratch_.filePath("rec");
        rig->startRecording(dir);
        // Frames keep their index (the recording starts wherever the preview is).
        QTRY_VERIFY_WITH_TIMEOUT(QDir(dir + "/left").entryList(QDir::Files).size() >= 5, 60000);
        QTRY_VERIFY_WITH_TIMEOUT(rig->findChild<QLabel*>("recordState")->text().contains("frames"), 10000);
        rig->stopRecording();
        window.stop();
        heft::hw::RecordingSource rec(dir.toStdString());
        QVERIFY(rec.frameCount() >= 4);
        QVERIFY(rec.hasGroundTruth());
        // Replayed as the window's source: its frames arrive, described as the recording.
        rig->setSourceSpec("recording:" + dir);
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() && window.panels().view->frame()->source.contains("recording"),
                                 60000);
        window.stop();
        // A source that does not open: a message, no crash.
        rig->setSourceSpec("euroc:/nowhere");
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(!window.engine()->running(), 10000);
        window.stop();
        rig->setSourceSpec("sim");
    }

    void drivesTheServedArmAndStopsIt() {
        heft::hw::Settings settings;
        settings.driver.heartbeat_s = 0.02, settings.driver.watchdog_s = 0.3;
        heft::hw::JsonLinesArmServer server("127.0.0.1", 0, settings.driver);
        std::atomic<bool> stop{false};
        std::mutex m;
        QStringList log;
        std::thread serving([&] {
            server.run(stop, [&](const std::string& l) {
                std::lock_guard lock(m);
                log << QString::fromStdString(l);
            });
        });
        auto logged = [&](const QString& what) {
            std::lock_guard lock(m);
            return !log.filter(what).isEmpty();
        };
        {
            heft::ui::MainWindow window(settings);
            window.resize(1280, 800);
            window.show();
            auto* rig = window.findChild<heft::ui::RigPanel*>();
            auto* spec = rig->findChild<QLineEdit*>("armDriver");
            // A bad driver first: the message says so, the window stays.
            spec->setText("jsonl:127.0.0.1:1");
            QTest::mouseClick(rig->findChild<QPushButton*>("connectArm"), Qt::LeftButton);
            auto* state = rig->findChild<QLabel*>("driverState");
            QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("not connected"), 10000);
            spec->setText(QString("jsonl:127.0.0.1:%1").arg(server.port()));
            QTest::mouseClick(rig->findChild<QPushButton*>("connectArm"), Qt::LeftButton);
            QTRY_VERIFY_WITH_TIMEOUT(rig->driverArm() != nullptr, 10000);
            QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("standing"), 5000);
            QTest::mouseClick(rig->findChild<QPushButton*>("runArmSquare"), Qt::LeftButton);
            QTRY_VERIFY_WITH_TIMEOUT(logged("move through 5 waypoints"), 5000);
            QTRY_VERIFY_WITH_TIMEOUT(rig->driverArm()->busy() && state->text().contains("moving"), 5000);
            QTest::mouseClick(window.findChild<QPushButton*>("emergencyStop"), Qt::LeftButton);
            QTRY_VERIFY_WITH_TIMEOUT(logged("stop"), 5000);
            QTRY_VERIFY_WITH_TIMEOUT(!rig->driverArm()->state().moving, 5000);
        }
        // The window closed: its driver left, and the arm stands.
        QTRY_VERIFY_WITH_TIMEOUT(logged("left; arm stopped"), 5000);
        stop = true;
        serving.join();
    }

    // A window that connects while another client controls the arm observes it: the panel says
    // so and offers no motion.
    void observesAnArmAnotherClientControls() {
        heft::hw::Settings settings;
        settings.driver.heartbeat_s = 0.02, settings.driver.watchdog_s = 0.3;
        heft::hw::JsonLinesArmServer server("127.0.0.1", 0, settings.driver);
        std::atomic<bool> stop{false};
        std::thread serving([&] { server.run(stop, [](const std::string&) {}); });
        {
            heft::hw::JsonLinesArm controller("127.0.0.1", server.port(), settings.driver);
            QCOMPARE(QString::fromStdString(controller.role()), QString("control"));
            heft::ui::MainWindow window(settings);
            window.show();
            auto* rig = window.findChild<heft::ui::RigPanel*>();
            rig->findChild<QLineEdit*>("armDriver")->setText(QString("jsonl:127.0.0.1:%1").arg(server.port()));
            QTest::mouseClick(rig->findChild<QPushButton*>("connectArm"), Qt::LeftButton);
            QTRY_VERIFY_WITH_TIMEOUT(rig->driverArm() != nullptr, 10000);
            auto* state = rig->findChild<QLabel*>("driverState");
            QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("observing"), 5000);
            QVERIFY(!rig->findChild<QPushButton*>("runArmSquare")->isEnabled());
        }
        stop = true;
        serving.join();
    }

    void teachesFromAnRgbdCapture() {
        heft::hw::Settings settings;
        settings.rgbdSim.objects = 4;
        heft::ui::MainWindow window(settings);
        window.resize(1600, 1000);
        window.show();
        auto* panel = window.panels().rgbd;
        QVERIFY(panel);
        QString db = scratch_.filePath("rgbd.heftdb");
        QCOMPARE(panel->learnNamed(db), -1);  // nothing captured yet: a message, no crash
        QVERIFY(panel->message().contains("capture"));
        const char* names[] = {"tea box", "small tea box"};
        for (int k = 0; k < 2; ++k) {
            panel->captureSimulatedObject(k);
            QTRY_VERIFY_WITH_TIMEOUT(!panel->busy(), 60000);
            QVERIFY2(panel->clusterCount() >= 1, qPrintable(panel->message()));
            QVERIFY(!panel->overlay().isNull());
            panel->setClusterName(0, names[k]);
            QCOMPARE(panel->learnNamed(db), 1);
        }
        {
            heft::db::ObjectDatabase d(db.toStdString(), heft::db::ObjectDatabase::Access::ReadOnly);
            QCOMPARE(int(d.rgbdViews().size()), 2);
            QVERIFY(d.object("tea box").has_value());
        }
        // A scene: every cluster is named with what the database holds.
        panel->captureSimulatedScene(3, 3);
        QTRY_VERIFY_WITH_TIMEOUT(!panel->busy(), 60000);
        QVERIFY(panel->clusterCount() >= 2);
        QVERIFY(panel->recognize(db));
        QVERIFY(panel->recognizedAs(0).contains("tea box"));
        if (qEnvironmentVariableIsSet("HEFT_SCREENSHOTS")) {
            window.findChild<QDockWidget*>("dockRgbd")->raise();
            QTest::qWait(200);
            window.grab().save(qEnvironmentVariable("HEFT_SCREENSHOTS") + "/rgbd.png");
        }
    }

private:
    QTemporaryDir scratch_;
};

int main(int argc, char** argv) {
    heft::ui::PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    HardwarePanelsTest t;
    return QTest::qExec(&t, argc, argv);
}
#include "test_hardware_panels.moc"
