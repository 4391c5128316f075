// The window runs the engine on its own thread and shows its frames, in 2D and 3D (under Xvfb).
#include "hw/settings.h"
#include "ui/live_engine.h"
#include "ui/main_window.h"
#include "ui/point_cloud_view.h"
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
        QTRY_VERIFY_WITH_TIMEOUT(window.cloudView()->pointCount() > 100, 10000);  // the 3D view follows
        window.stop();
        QVERIFY(!window.engine()->running());
    }
};

int main(int argc, char** argv) {
    heft::ui::PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    MainWindowTest t;
    return QTest::qExec(&t, argc, argv);
}
#include "test_main_window.moc"
