// What a frame costs the GUI thread: the stereo view painting a 640x480 pair with 2000 trajectory
// trails (12 positions each), 1000 stereo features with correspondences and a snapshot's markers.
//   QT_QPA_PLATFORM=offscreen build/release/tests/heft_gui_bench
#include "ui/point_cloud_view.h"
#include "ui/scene_of_frame.h"
#include "ui/stereo_view.h"

#include <QApplication>
#include <QtTest/QtTest>

#include <random>

using namespace heft::ui;

namespace {

std::shared_ptr<LiveFrame> benchFrame() {
        auto f = std::make_shared<LiveFrame>();
        f->left = QImage(640, 480, QImage::Format_RGB888);
        f->left.fill(QColor(90, 100, 110));
        f->right = f->left;
        f->session = "teaching bench";
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> x(0, 640), y(0, 480), d(-3, 3);
        for (int i = 0; i < 2000; ++i) {
            LiveTrack t;
            t.id = i, t.label = i % 4 - 1;
            QPointF p(x(rng), y(rng));
            QVector3D q(float(x(rng) / 640 - 0.5), float(y(rng) / 480 - 0.5), 0.8f);
            for (int k = 0; k < 12; ++k) {
                t.trail.push_back(p += QPointF(d(rng), d(rng)));
                t.trail_m.push_back(q += QVector3D(float(d(rng)), float(d(rng)), 0) * 0.001f);
            }
            t.head = p, t.head_m = q;
            f->tracks.push_back(t);
        }
        for (int i = 0; i < 1000; ++i) {
            QPointF p(x(rng), y(rng));
            f->features.push_back({p, p - QPointF(40, 0), 0.8f, {}});
        }
        for (int i = 0; i < 80; ++i) f->snapshot.push_back({QPointF(x(rng), y(rng)), {}, i % 3});
        return f;
}

}  // namespace

class StereoViewBench : public QObject {
    Q_OBJECT
private slots:
    // The 3D view's share of a frame on the GUI thread: the scene built from the frame and handed
    // to VTK (2000 heads, 2000 trails of 12 points, workspace, frustums). Rendering is VTK's.
    void scene3DOfAFrameWith2000Trails() {
        auto f = benchFrame();
        f->focal_px = 500, f->resolution = QSize(640, 480), f->baseline_m = 0.12;
        for (int i = 0; i < 8; ++i) f->workspaceCorners_m.push_back(QVector3D(i & 1, i & 2, i & 4) * 0.2f);
        std::vector<QVector3D> path(300, QVector3D(0, 0, 0.8f));
        PointCloudView cloud;
        QBENCHMARK { cloud.setScene(sceneOf(*f, path)); }
        QCOMPARE(cloud.pointCount(), size_t(2080));
    }

    // Without the correspondence lines (the teaching view: trails, features, snapshot markers).
    void paintTeachingFrameWith2000Trails() {
        StereoView view;
        view.resize(1280, 480);
        view.setShowMatches(false);
        view.showFrame(benchFrame());
        QImage target(view.size(), QImage::Format_RGB32);
        QBENCHMARK { view.render(&target); }
    }

    // Everything on: 1000 correspondences across the pair as well.
    void paintFrameWith2000TrailsAndCorrespondences() {
        auto f = benchFrame();
        StereoView view;
        view.resize(1280, 480);
        view.showFrame(f);
        QImage target(view.size(), QImage::Format_RGB32);
        QBENCHMARK { view.render(&target); }
        if (qEnvironmentVariableIsSet("HEFT_BENCH_PARTS")) {
            QElapsedTimer t;
            auto noTracks = std::make_shared<LiveFrame>(*f);
            noTracks->tracks.clear();
            view.showFrame(noTracks);
            t.start();
            for (int i = 0; i < 5; ++i) view.render(&target);
            qInfo() << "without trails" << t.elapsed() / 5.0 << "ms";
            view.setShowMatches(false);
            t.start();
            for (int i = 0; i < 5; ++i) view.render(&target);
            qInfo() << "without trails and correspondences" << t.elapsed() / 5.0 << "ms";
            view.setShowMatches(true);
            auto bare = std::make_shared<LiveFrame>(*noTracks);
            bare->features.clear();
            view.showFrame(bare);
            t.start();
            for (int i = 0; i < 5; ++i) view.render(&target);
            qInfo() << "images only" << t.elapsed() / 5.0 << "ms";
        }
    }
};

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    StereoViewBench b;
    return QTest::qExec(&b, argc, argv);
}
#include "bench_stereo_view.moc"
