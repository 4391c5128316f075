// The VTK 3D view renders under Xvfb (QOpenGLWidget does not work on the offscreen platform):
// 10,000 points and some polylines reach Qt's framebuffer, and picking finds a point.
#include "ui/point_cloud_view.h"

#include <QApplication>
#include <QtTest/QtTest>

#include <random>

using namespace heft::ui;

class PointCloudViewTest : public QObject {
    Q_OBJECT
private slots:
    void rendersPointsAndLines() {
        PointCloudView view;
        view.resize(640, 480);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        Scene3D scene;
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> x(-0.3f, 0.3f), z(0.5f, 1.0f);
        for (int i = 0; i < 10000; ++i) scene.points.push_back({QVector3D(x(rng), x(rng), z(rng)), QColor(255, 40, 40)});
        scene.lines.push_back({{QVector3D(-0.3f, 0.1f, 0.45f), QVector3D(0.3f, 0.1f, 0.45f)}, QColor(40, 255, 40)});  // in front
        scene.boxes.push_back({QVector3D(-0.3f, -0.3f, 0.5f), QVector3D(0.3f, 0.3f, 1.0f), QColor(200, 200, 40)});
        view.setScene(scene);
        QCOMPARE(view.pointCount(), size_t(10000));
        QImage shot = view.grabFramebuffer();
        if (qEnvironmentVariableIsSet("HEFT_GUI_SHOTS")) shot.save(qEnvironmentVariable("HEFT_GUI_SHOTS") + "/point_cloud_view.png");
        QCOMPARE(shot.size(), QSize(640, 480) * view.devicePixelRatio());
        int red = 0, green = 0;
        for (int y = 0; y < shot.height(); ++y)
            for (int xx = 0; xx < shot.width(); ++xx) {
                QColor c = shot.pixelColor(xx, y);
                if (c.red() > 200 && c.green() < 90) ++red;
                if (c.green() > 150 && c.red() < 120 && c.blue() < 120) ++green;
                QCOMPARE(c.alpha(), 255);
            }
        QVERIFY2(red > 5000, qPrintable(QString("red pixels: %1").arg(red)));
        QVERIFY2(green > 50, qPrintable(QString("green pixels: %1").arg(green)));
        // Picking at the centre finds one of the points (the cloud fills the middle of the view).
        QVERIFY(view.pick(QPoint(320, 240)) >= 0);
    }
};

int main(int argc, char** argv) {
    PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    PointCloudViewTest t;
    return QTest::qExec(&t, argc, argv);
}
#include "test_point_cloud_view.moc"
