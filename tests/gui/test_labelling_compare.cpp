// The labelling and comparison modes through their widgets, under Xvfb, on a small Figure 8 run
// (2 objects, 3 snapshots, 2 scenes each) made by the heft command: a simulated test image is
// labelled with a polygon traced on the object's outline and two feature clicks, saved, reopened
// and checked against the simulator's ground truth; the comparison view shows the command's numbers.
#include "core/db/object_database.h"
#include "core/label/label_files.h"
#include "core/recog/comparison.h"
#include "hw/settings.h"
#include "ui/compare_panel.h"
#include "ui/label_canvas.h"
#include "ui/labelling_panel.h"
#include "ui/main_window.h"
#include "ui/database_controller.h"
#include "ui/teaching_controller.h"
#include "ui/scene_panel.h"
#include "ui/point_cloud_view.h"

#include <QApplication>
#include <QBarSeries>
#include <QBarSet>
#include <QFileInfo>
#include <QJsonArray>
#include <QLabel>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineSeries>
#include <QListWidget>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QWheelEvent>
#include <QDockWidget>
#include <QScrollArea>
#include <QScrollBar>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QtTest/QtTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sqlite3.h>

using namespace heft;

namespace {

void showLarge(ui::MainWindow& window) {
    window.resize(1800, 1000);
    window.show();
}

}  // namespace

class LabellingCompareTest : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    QString fig8Dir_;

private slots:
    void initTestCase() {
        fig8Dir_ = dir_.filePath("fig8");
        QProcess p;
        p.start(HEFT_EXECUTABLE, {"experiment", "fig8", "--objects", "2", "--snapshots", "3", "--scenes", "2", "--out",
                                  fig8Dir_, "--json", fig8Dir_ + "/fig8.json"});
        QVERIFY(p.waitForFinished(300000));
        QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
    }

    void labelASimulatedImageThroughTheWidgets() {
        // The simulator's labelled image, its pixels written out as a file as an operator would get it.
        db::ObjectDatabase truthDb((fig8Dir_ + "/testset.heftdb").toStdString(), db::ObjectDatabase::Access::ReadOnly);
        db::TestImage truth = truthDb.testImages(true).front();
        int objectValue = -1;
        for (const auto& [v, c] : truth.classes)
            if (c.kind == "object" && cv::countNonZero(truth.labels == v) > 0) objectValue = v;
        QVERIFY(objectValue >= 2);
        QString png = dir_.filePath("scene.png");
        QVERIFY(cv::imwrite(png.toStdString(), truth.left));

        hw::Settings settings;
        ui::MainWindow window(settings);
        showLarge(window);
        window.showLabelling();
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));  // shortcuts need an active window
        ui::LabellingPanel* panel = window.panels().labelling;
        QString db = dir_.filePath("labelled.heftdb");
        QVERIFY2(panel->openTestSet(db), qPrintable(panel->message()));
        // An image that no longer exists is refused by name; the good one is added.
        QVERIFY(!panel->addImages({png, dir_.filePath("gone.png")}));
        QVERIFY2(panel->message().contains("gone.png"), qPrintable(panel->message()));
        QCOMPARE(panel->imageCount(), 1);
        QVERIFY(panel->imageList()->item(0)->text().startsWith("\u2022"));  // unlabelled

        ui::LabelCanvas* canvas = panel->canvas();
        QTRY_VERIFY(canvas->isVisible() && canvas->width() > 300);
        // The polygon: the object's outline in the ground truth, clicked corner by corner, Enter closes it.
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(truth.labels == objectValue, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
        auto largest = *std::max_element(contours.begin(), contours.end(),
                                         [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
        std::vector<cv::Point> outline;
        cv::approxPolyDP(largest, outline, 1.0, true);
        QVERIFY(outline.size() >= 4);
        std::string objectName = truth.classes.at(objectValue).object;
        panel->setCurrentClass("object", QString::fromStdString(objectName));
        canvas->setTool(ui::LabelCanvas::Tool::Polygon);
        for (const auto& c : outline)
            QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->fromImage(QPointF(c.x, c.y)).toPoint());
        QTest::keyClick(canvas, Qt::Key_Return);
        QCOMPARE(panel->undoStack()->count(), 1);

        // Two feature clicks: two features the simulator says lie on the arm become arm.
        panel->setCurrentClass("arm");
        canvas->setTool(ui::LabelCanvas::Tool::Feature);
        std::vector<cv::Point2f> onArm;
        for (const auto& f : canvas->features())
            if (truth.labels.at<uint8_t>(cv::Point(int(std::lround(f.x)), int(std::lround(f.y)))) == 1 && onArm.size() < 2)
                onArm.push_back(f);
        QCOMPARE(onArm.size(), size_t(2));
        for (auto f : onArm) QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->fromImage(QPointF(f.x, f.y)).toPoint());
        QCOMPARE(panel->undoStack()->count(), 3);
        auto armAt = [&](const cv::Mat& m, cv::Point2f f) { return m.at<uint8_t>(cv::Point(int(std::lround(f.x)), int(std::lround(f.y)))) == 1; };
        QVERIFY(armAt(canvas->mask(), onArm[1]));
        panel->undoStack()->undo();
        QVERIFY(!armAt(canvas->mask(), onArm[1]));
        panel->undoStack()->redo();
        QVERIFY(armAt(canvas->mask(), onArm[1]));
        QTest::keySequence(canvas, QKeySequence::Save);
        QVERIFY2(panel->message().contains("saved"), qPrintable(panel->message()));

        // Reopened: the labels are there, the object where the simulator has it for >= 95% of features.
        db::ObjectDatabase reopened(db.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        db::TestImage mine = reopened.testImages(true).front();
        QVERIFY(!mine.labels.empty());
        QCOMPARE(mine.labelledBy, std::string("operator"));
        int mineObject = -1;
        for (const auto& [v, c] : mine.classes)
            if (c.kind == "object" && c.object == objectName) mineObject = v;
        QVERIFY(mineObject >= 2);
        for (auto f : onArm) QVERIFY(armAt(mine.labels, f));
        double agreement = labelAgreement(mine.labels == mineObject, truth.labels == objectValue, canvas->features());
        qInfo() << "object/not-object agreement with the simulator:" << agreement << "over" << canvas->features().size() << "features";
        QVERIFY(agreement >= 0.95);

        // The wheel zooms about the cursor (the pixel under it stays), 0 fits again.
        QPointF at(canvas->width() * 0.3, canvas->height() * 0.6);
        QPointF before = canvas->toImage(at);
        QWheelEvent wheel(at, canvas->mapToGlobal(at), QPoint(), QPoint(0, 360), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(canvas, &wheel);
        QVERIFY(canvas->zoom() > 1.9);
        QVERIFY((canvas->toImage(at) - before).manhattanLength() < 0.5);
        canvas->setFocus();
        QTest::keyClick(canvas, Qt::Key_0);
        QCOMPARE(canvas->zoom(), 1.0);

        // Export and import round trip; a mask of the wrong size is refused and changes nothing.
        QString out = dir_.filePath("labels");
        QVERIFY(panel->exportLabels(out));
        QString bad = dir_.filePath("bad-labels");
        QDir().mkpath(bad);
        for (const auto& f : QDir(out).entryList(QDir::Files)) QFile::copy(out + "/" + f, bad + "/" + f);
        QString pngName = QDir(bad).entryList({"*.png"}).front();
        cv::imwrite((bad + "/" + pngName).toStdString(), cv::Mat(10, 10, CV_8U, cv::Scalar(0)));
        QVERIFY(!panel->importLabels(bad));
        QVERIFY2(panel->message().contains("10x10"), qPrintable(panel->message()));
        db::ObjectDatabase still(db.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        QCOMPARE(cv::countNonZero(still.testImages(true).front().labels != mine.labels), 0);
        QVERIFY(panel->importLabels(out));
    }

    // The manual baseline: two snapshots of a taught object segmented through the widgets (a polygon
    // over the left half of the image), then a manual database whose features follow the masks.
    void segmentSnapshotsByHandIntoAManualDatabase() {
        hw::Settings settings;
        ui::MainWindow window(settings);
        showLarge(window);
        window.showLabelling();
        ui::LabellingPanel* panel = window.panels().labelling;
        QString source = fig8Dir_ + "/auto.heftdb";
        db::ObjectDatabase src(source.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        std::string object = src.taughtObjects().front().name;
        QVERIFY(panel->openTestSet(dir_.filePath("manual-set.heftdb")));
        QVERIFY2(panel->addSnapshotsOf(source, QString::fromStdString(object), 2), qPrintable(panel->message()));
        QCOMPARE(panel->imageCount(), 2);
        QVERIFY(!panel->addSnapshotsOf(source, "no such object"));
        QVERIFY(panel->message().contains("no such object"));
        ui::LabelCanvas* canvas = panel->canvas();
        QTRY_VERIFY(canvas->isVisible() && canvas->width() > 300);
        for (int row = 0; row < 2; ++row) {
            QVERIFY(panel->selectImage(row));
            panel->setCurrentClass("object", QString::fromStdString(object));
            canvas->setTool(ui::LabelCanvas::Tool::Polygon);
            for (QPointF c : {QPointF(0, 0), QPointF(319, 0), QPointF(319, 479), QPointF(0, 479)})
                QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->fromImage(c).toPoint());
            QTest::keyClick(canvas, Qt::Key_Return);
            QVERIFY(panel->save());
        }
        QString manual = dir_.filePath("hand.heftdb");
        QVERIFY2(panel->buildManualDatabase(source, manual), qPrintable(panel->message()));
        db::ObjectDatabase m(manual.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        auto taught = m.taughtObject(object);
        QVERIFY(taught);
        QCOMPARE(taught->snapshots.size(), size_t(2));
        int objectFeatures = 0, checked = 0;
        for (const auto& s : taught->snapshots)
            for (const auto& f : s.features) {
                bool left = f.feature.left.pt.x < 318.5;
                bool right = f.feature.left.pt.x > 320.5;
                if (left) {
                    QVERIFY(f.label == FeatureLabel::Object);
                    ++objectFeatures;
                }
                if (right) QVERIFY(f.label == FeatureLabel::Background);
                checked += left || right;
            }
        QVERIFY(objectFeatures > 10 && checked > 20);
        QVERIFY(m.check().empty());
    }

    void comparisonShowsTheCommandsNumbers() {
        QFile f(fig8Dir_ + "/fig8.json");
        QVERIFY(f.open(QIODevice::ReadOnly));
        QJsonObject fig8 = QJsonDocument::fromJson(f.readAll()).object();
        double autoFinal = fig8["auto_final"].toObject()["detected"].toDouble();
        double manual = fig8["manual"].toObject()["detected"].toDouble();

        hw::Settings settings;
        ui::MainWindow window(settings);
        showLarge(window);
        window.showComparison();
        ui::ComparePanel* panel = window.panels().compare;
        QSignalSpy done(panel, &ui::ComparePanel::finished);
        panel->setInputs(fig8Dir_ + "/auto.heftdb", fig8Dir_ + "/manual.heftdb", fig8Dir_ + "/testset.heftdb");
        // Issue 40: Compare had no progress and no cancel. Cancelled, it says so and keeps nothing.
        panel->compare();
        QVERIFY(panel->progressBar()->isVisible());
        auto* cancel = panel->findChild<QPushButton*>("cancelComparison");
        QVERIFY(cancel && cancel->isEnabled());
        QTest::mouseClick(cancel, Qt::LeftButton);
        QVERIFY(done.wait(300000));
        QCOMPARE(done.first().at(0).toBool(), false);
        QVERIFY2(done.takeFirst().at(1).toString().contains("cancelled"), qPrintable(panel->summary()->text()));
        QVERIFY(!panel->score(0) && !panel->progressBar()->isVisible());
        // Run to its end, the bar counts the steps of each phase.
        int mostSteps = 0;
        QTimer watch;
        connect(&watch, &QTimer::timeout, this, [&] { mostSteps = std::max(mostSteps, panel->progressBar()->maximum()); });
        watch.start(20);
        panel->compare();
        QVERIFY(done.wait(300000));
        watch.stop();
        QVERIFY2(mostSteps >= 2, qPrintable(QString::number(mostSteps)));
        QVERIFY2(done.takeFirst().at(0).toBool(), qPrintable(panel->summary()->text()));
        QVERIFY(panel->curveSeries()->count() == 3);
        QCOMPARE(panel->curveSeries()->at(2).y(), autoFinal);
        QCOMPARE(panel->secondLine()->at(0).y(), manual);
        QCOMPARE(panel->score(0)->score.detected.mean, autoFinal);
        for (int k = 0; k < 3; ++k)
            QCOMPARE(panel->curveSeries()->at(k).y(), fig8["auto"].toArray()[k].toObject()["detected"].toDouble());
        QCOMPARE(panel->barSeries()->count(), 2);
        QVERIFY(panel->summary()->text().contains(QString::number(autoFinal, 'f', 3)));
        // The results fit the dock: the drawn matches do not set the panel's minimum size, and a
        // fig8 test set is not the autonomous database's own snapshots.
        QTest::qWait(100);
        QVERIFY2(panel->minimumSizeHint().height() < 600,
                 qPrintable(QString("the compare panel needs %1 px").arg(panel->minimumSizeHint().height())));
        QVERIFY(!panel->trainingImagesWarning()->isVisible());
        auto* scroll = qobject_cast<QScrollArea*>(window.findChild<QDockWidget*>("dockCompare")->widget());
        QVERIFY(scroll);
        QVERIFY2(!scroll->verticalScrollBar()->isVisible(),
                 qPrintable(QString("the compare panel is %1 px high in a %2 px dock").arg(panel->height()).arg(scroll->viewport()->height())));
        QVERIFY(panel->savePlots(dir_.filePath("plots")));
        for (const char* name : {"per-object.png", "per-object.svg", "figure8.png", "figure8.svg"})
            QVERIFY2(QFileInfo(dir_.filePath("plots/") + name).size() > 0, name);
        QVERIFY(panel->saveNumbers(dir_.filePath("compare.json"), dir_.filePath("compare.csv")));
        QVERIFY(QFileInfo(dir_.filePath("compare.json")).size() > 0);

        // Bad input: a file that is not a Heft database, and a database of another descriptor type.
        QFile junk(dir_.filePath("junk.heftdb"));
        QVERIFY(junk.open(QIODevice::WriteOnly));
        junk.write("not a database at all");
        junk.close();
        panel->setInputs(junk.fileName(), fig8Dir_ + "/manual.heftdb", fig8Dir_ + "/testset.heftdb");
        panel->compare();
        QVERIFY(done.wait(60000));
        QCOMPARE(done.takeFirst().at(0).toBool(), false);
        QVERIFY2(panel->summary()->text().contains("junk.heftdb"), qPrintable(panel->summary()->text()));
        QString other = dir_.filePath("other-descriptors.heftdb");
        QFile::copy(fig8Dir_ + "/manual.heftdb", other);
        sqlite3* raw = nullptr;
        QCOMPARE(sqlite3_open(other.toUtf8().constData(), &raw), SQLITE_OK);
        QCOMPARE(sqlite3_exec(raw, "UPDATE features SET descriptor = substr(descriptor, 1, 64), descriptor_len = 64",
                              nullptr, nullptr, nullptr), SQLITE_OK);
        sqlite3_close(raw);
        panel->setInputs(fig8Dir_ + "/auto.heftdb", other, fig8Dir_ + "/testset.heftdb");
        panel->compare();
        QVERIFY(done.wait(120000));
        QCOMPARE(done.takeFirst().at(0).toBool(), false);
        QVERIFY2(panel->summary()->text().contains("descriptor"), qPrintable(panel->summary()->text()));
        QCOMPARE(panel->score(0)->score.detected.mean, autoFinal);  // the last good comparison stays
    }
};

int main(int argc, char** argv) {
    qputenv("HEFT_NO_DIALOGS", "1");
    QTemporaryDir config;
    qputenv("XDG_CONFIG_HOME", config.path().toUtf8());
    heft::ui::PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    LabellingCompareTest t;
    return QTest::qExec(&t, argc, argv);
}
#include "test_labelling_compare.moc"
