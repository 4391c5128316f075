#include "ui/window_placement.h"

#include <QGuiApplication>
#include <QScreen>
#include <QTimer>
#include <QWidget>

#include <algorithm>

namespace heft::ui {

namespace {
QRect workArea(const QWidget& window) {
    const QScreen* screen = window.screen() ? window.screen() : QGuiApplication::primaryScreen();
    return screen->availableGeometry();
}
}  // namespace

bool keepFrameInsideWorkArea(QWidget& window) {
    if (window.isMaximized() || window.isFullScreen()) return false;  // the window manager placed it
    const QRect area = workArea(window), frame = window.frameGeometry(), inner = window.geometry();
    if (area.contains(frame)) return false;
    // The frame's margins (title bar, borders) stay as the window manager draws them.
    const int left = inner.left() - frame.left(), top = inner.top() - frame.top();
    const int right = frame.right() - inner.right(), bottom = frame.bottom() - inner.bottom();
    const QSize size(std::min(inner.width(), area.width() - left - right), std::min(inner.height(), area.height() - top - bottom));
    QRect placed(frame.topLeft(), size + QSize(left + right, top + bottom));
    placed.moveLeft(std::clamp(placed.left(), area.left(), area.right() - placed.width() + 1));
    placed.moveTop(std::clamp(placed.top(), area.top(), area.bottom() - placed.height() + 1));
    window.resize(size);
    window.move(placed.topLeft());  // move() places the frame's top-left corner
    return true;
}

void showPlaced(QWidget& window, bool fillWorkArea) {
    if (fillWorkArea) {
        window.setGeometry(workArea(window));  // what stays without a window manager
        window.showMaximized();
        return;
    }
    window.show();
    // The frame is known once the window manager has framed the window: check it then.
    QTimer::singleShot(200, &window, [&window] { keepFrameInsideWorkArea(window); });
}

}  // namespace heft::ui
