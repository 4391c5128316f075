// The window fits the screen it runs on (ctest runs it at 1024x768, 1280x800 and 1920x1080, under
// openbox): its frame inside the work area at first start, after resizing and after a restart, its
// minimum size, and, with each dock shown in turn, every button of that dock fully on the screen
// (scrolled into view where the dock scrolls) and no toolbar cut short, before and during a
// session. Also the live view's use of its space: the correspondences thinned, the left image
// alone in a narrow pane.
#include "hw/settings.h"
#include "ui/main_window.h"
#include "ui/database_controller.h"
#include "ui/teaching_controller.h"
#include "ui/scene_panel.h"
#include "ui/point_cloud_view.h"
#include "ui/stereo_view.h"
#include "ui/window_placement.h"
#include "isolated_home.h"

#include <QApplication>
#include <QDockWidget>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QTemporaryDir>
#include <QToolBar>
#include <QtTest/QtTest>

using namespace heft;

namespace {

// Null when `w` is wholly visible: inside every ancestor up to the window, and the window inside
// the screen; otherwise what cuts it off.
QString cutOff(QWidget* w, const QRect& screen) {
    QRect r(QPoint(0, 0), w->size());
    for (QWidget* a = w; a->parentWidget(); a = a->parentWidget()) {
        r.translate(a->pos());  // into the parent's coordinates
        if (!a->parentWidget()->rect().contains(r))
            return QString("cut off by %1 '%2'").arg(a->parentWidget()->metaObject()->className(), a->parentWidget()->objectName());
    }
    QRect global(w->mapToGlobal(QPoint(0, 0)), w->size());
    if (!screen.contains(global))
        return QString("off the %1x%2 screen at (%3, %4)").arg(screen.width()).arg(screen.height()).arg(global.x()).arg(global.y());
    return {};
}

QString describe(QAbstractButton* b) { return QString("'%1' (%2)").arg(b->text(), b->objectName()); }

}  // namespace

class WindowFitsTest : public QObject {
    Q_OBJECT
    QRect screen_;

    static bool managed() { return qgetenv("HEFT_TEST_WM") == "openbox"; }

    static QString rect(const QRect& r) { return QString("%1x%2 at (%3, %4)").arg(r.width()).arg(r.height()).arg(r.x()).arg(r.y()); }

    void checkMinimumSize(ui::MainWindow& window, const char* when) {
        QSize min = window.minimumSizeHint().expandedTo(window.minimumSize());
        QVERIFY2(min.width() <= screen_.width() && min.height() <= screen_.height(),
                 qPrintable(QString("%1: the window needs at least %2x%3 on a %4x%5 screen")
                                .arg(when).arg(min.width()).arg(min.height()).arg(screen_.width()).arg(screen_.height())));
        checkFrameInside(window, when);
    }

    // The whole frame (title bar and borders too, where a window manager draws them) inside the
    // screen's work area.
    void checkFrameInside(QWidget& window, const char* when) {
        const QRect area = QGuiApplication::primaryScreen()->availableGeometry();
        QVERIFY2(area.contains(window.frameGeometry()),
                 qPrintable(QString("%1: the window's frame is %2, the work area %3").arg(when, rect(window.frameGeometry()), rect(area))));
    }

    // Under a window manager, the frame has arrived (its title bar above the window) and settled.
    static void waitForFrame(QWidget& window) {
        if (managed()) QTRY_VERIFY_WITH_TIMEOUT(window.frameGeometry().top() < window.geometry().top(), 5000);
        QTest::qWait(300);
    }

    // Every toolbar of the dock shows all its actions: none hidden behind the overflow button.
    void checkToolBars(QDockWidget* dock) {
        for (QToolBar* bar : dock->widget()->findChildren<QToolBar*>()) {
            auto* more = bar->findChild<QWidget*>("qt_toolbar_ext_button");
            QVERIFY2(!more || !more->isVisible(),
                     qPrintable(QString("dock '%1': its toolbar overflows (%2 px wide, %3 needed)").arg(dock->windowTitle()).arg(bar->width()).arg(bar->sizeHint().width())));
        }
    }

    // Every visible push button of the dock, scrolled into view, lies wholly on the screen.
    void checkDock(ui::MainWindow& window, QDockWidget* dock) {
        dock->show();
        dock->raise();
        QApplication::processEvents();
        QTest::qWait(50);
        auto buttons = dock->widget()->findChildren<QPushButton*>();
        int checked = 0;
        for (QPushButton* b : buttons) {
            if (!b->isVisible()) continue;  // on a tab page not shown
            if (auto* scroll = qobject_cast<QScrollArea*>(dock->widget())) {
                scroll->ensureWidgetVisible(b, 0, 0);
                QApplication::processEvents();
            }
            QString why = cutOff(b, screen_);
            QVERIFY2(why.isEmpty(), qPrintable(QString("dock '%1', button %2: %3").arg(dock->windowTitle(), describe(b), why)));
            ++checked;
        }
        checkToolBars(dock);
        qInfo("%s: %d buttons on screen", qPrintable(dock->windowTitle()), checked);
        // On a full-HD screen nothing needs scrolling.
        if (auto* scroll = qobject_cast<QScrollArea*>(dock->widget()); scroll && screen_.height() >= 1000)
            QVERIFY2(!scroll->verticalScrollBar()->isVisible() && !scroll->horizontalScrollBar()->isVisible(),
                     qPrintable(QString("dock '%1' scrolls: its panel is %2x%3 in a %4x%5 view").arg(dock->windowTitle())
                                    .arg(scroll->widget()->width()).arg(scroll->widget()->height())
                                    .arg(scroll->viewport()->width()).arg(scroll->viewport()->height())));
        (void)window;
    }

    void checkEveryDock(ui::MainWindow& window) {
        const char* docks[] = {"dockTeaching", "dockRig", "dock3d", "dockSettings", "dockReview",
                               "dockLabelling", "dockCompare", "dockRgbd", "dockLog"};
        for (const char* name : docks) {
            auto* dock = window.findChild<QDockWidget*>(name);
            QVERIFY2(dock, name);
            checkDock(window, dock);
            if (QTest::currentTestFailed()) return;
        }
        // Labelling and comparison from the Tools menu take half the window: still on screen.
        window.showLabelling();
        checkDock(window, window.findChild<QDockWidget*>("dockLabelling"));
        window.showComparison();
        checkDock(window, window.findChild<QDockWidget*>("dockCompare"));
        auto* estop = window.findChild<QPushButton*>("emergencyStop");
        QVERIFY(estop && estop->isVisible());
        QString why = cutOff(estop, screen_);
        QVERIFY2(why.isEmpty(), qPrintable("EMERGENCY STOP: " + why));
    }

    // As `heft gui` shows it on a first start.
    bool showOnWholeScreen(ui::MainWindow& window) {
        ui::showPlaced(window, true);
        if (!QTest::qWaitForWindowExposed(&window)) return false;
        waitForFrame(window);
        return true;
    }

private slots:
    void initTestCase() { screen_ = QGuiApplication::primaryScreen()->geometry(); }

    void fitsBeforeAndDuringASession() {
        hw::Settings settings;
        ui::MainWindow window(settings);
        QVERIFY(showOnWholeScreen(window));
        checkMinimumSize(window, "at start");
        checkEveryDock(window);
        if (QTest::currentTestFailed()) return;

        window.start();  // the preview: per-frame statistics in the status bar must not widen the window
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() != nullptr, 60000);
        QTest::qWait(1500);
        checkMinimumSize(window, "during the preview");
        checkEveryDock(window);
        window.stop();
    }

    // After the operator resizes the window past the screen, and after a restart that restores a
    // layout saved on a larger screen, the frame is back inside the work area.
    void frameStaysInsideAfterResizeAndRestart() {
        hw::Settings settings;
        QByteArray saved;
        {
            ui::MainWindow window(settings);
            QVERIFY(showOnWholeScreen(window));
            checkFrameInside(window, "at first start");
            window.showNormal();
            QApplication::processEvents();
            window.setGeometry(QRect(QPoint(-40, -40), screen_.size() + QSize(200, 150)));
            QTest::qWait(300);
            ui::keepFrameInsideWorkArea(window);
            waitForFrame(window);
            checkFrameInside(window, "after a resize past the screen");
            window.showMaximized();
            waitForFrame(window);
            checkFrameInside(window, "maximised again");
            window.showNormal();
            window.setGeometry(QRect(QPoint(-40, -40), screen_.size() + QSize(400, 300)));
            QTest::qWait(300);
            saved = window.saveGeometry();
        }
        ui::MainWindow window(settings);
        QVERIFY(window.restoreGeometry(saved));
        ui::showPlaced(window, false);
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QTest::qWait(600);  // showPlaced checks the frame once the window manager has framed it
        checkFrameInside(window, "after a restart");
    }

    void stereoViewUsesItsSpace() {
        hw::Settings settings;
        ui::MainWindow window(settings);
        QVERIFY(showOnWholeScreen(window));
        window.start();
        QTRY_VERIFY_WITH_TIMEOUT(window.panels().view->frame() != nullptr, 60000);
        ui::StereoView* view = window.panels().view;
        // A narrow pane shows the left image alone, a wide one both.
        view->resize(640, 700);
        QCOMPARE(view->shownLayout(), ui::StereoView::Layout::LeftOnly);
        view->resize(1280, 480);
        QCOMPARE(view->shownLayout(), ui::StereoView::Layout::SideBySide);
        // Correspondences: a readable number of lines, not every stereo feature.
        view->setShowMatches(true);
        QTRY_VERIFY_WITH_TIMEOUT(view->frame()->features.size() > ui::StereoView::kMaxCorrespondences, 20000);
        view->grab();
        QVERIFY(view->correspondencesDrawn() > 0);
        QVERIFY(view->correspondencesDrawn() <= ui::StereoView::kMaxCorrespondences);
        window.stop();
    }
};

int main(int argc, char** argv) {
    heft::test::IsolatedHome home;
    heft::ui::PointCloudView::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    WindowFitsTest t;
    return QTest::qExec(&t, argc, argv);
}
#include "test_window_fits.moc"
