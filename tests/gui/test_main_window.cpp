// The window runs the engine on its own thread and shows its frames (offscreen platform).
#include "hw/settings.h"
#include "ui/live_engine.h"
#include "ui/main_window.h"
#include "ui/stereo_view.h"

#include <QtTest/QtTest>

class MainWindowTest : public QObject {
    Q_OBJECT
private slots:
    void showsLiveFramesWithFeatures() {
        heft::hw::Settings settings;
        heft::ui::MainWindow window(settings);
        window.resize(1280, 520);
        window.show();
        QVERIFY(!window.stereoView()->frame());
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(window.stereoView()->frame() != nullptr, 60000);
        auto frame = window.stereoView()->frame();
        QCOMPARE(frame->left.size(), QSize(640, 480));
        QVERIFY(frame->features.size() > 100);
        QImage shot = window.grab().toImage();
        QVERIFY(!shot.isNull());
        window.stop();
        QVERIFY(!window.engine()->running());
    }
};

QTEST_MAIN(MainWindowTest)
#include "test_main_window.moc"
