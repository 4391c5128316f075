#include "ui/emergency_stop.h"

#include <QApplication>
#include <QDialog>
#include <QKeyEvent>
#include <QMainWindow>
#include <QMenuBar>
#include <QMouseEvent>
#include <QPushButton>

#include <utility>

namespace heft::ui {

EmergencyStop::EmergencyStop(QMainWindow* window, std::function<void()> stop)
    : QObject(window), window_(window), stop_(std::move(stop)) {
    button_ = new QPushButton(tr("EMERGENCY STOP"), window);
    button_->setObjectName("emergencyStop");
    button_->setStyleSheet("QPushButton { background: #c62828; color: white; font-weight: bold; padding: 4px 12px; }");
    button_->setToolTip(tr("Stop the arm and the engine at once, whatever is running (Esc; the space bar while a "
                           "session runs, whatever has the focus)"));
    button_->setFocusPolicy(Qt::NoFocus);  // a click never takes the focus from what the operator typed in
    // On press, not release, and before the button repaints itself (QAbstractButton repaints
    // before it emits pressed, and a repaint that composes the 3D view can take a busy machine
    // hundreds of milliseconds): a mouse press is acted on in the event filter, as it arrives.
    // A click that comes some other way (accessibility, click()) still stops through pressed.
    connect(button_, &QPushButton::pressed, this, [this] {
        if (!std::exchange(pressHandled_, false)) stop_();
    });
    window->menuBar()->setCornerWidget(button_, Qt::TopRightCorner);
    qApp->installEventFilter(this);
}

EmergencyStop::~EmergencyStop() { qApp->removeEventFilter(this); }

bool EmergencyStop::eventFilter(QObject* watched, QEvent* event) {
    if (watched == button_ && event->type() == QEvent::MouseButtonPress &&
        static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton && button_->isEnabled()) {
        stop_();
        pressHandled_ = true;  // the pressed() that follows is this press
        return false;          // the button still shows it is pressed
    }
    if (event->type() == QEvent::Show && armed_) {
        // Sent before the window is shown (QWidgetPrivate::show_helper): the dialog's own event
        // loop still runs, but the main window and its stop button stay usable behind it.
        if (auto* dialog = qobject_cast<QDialog*>(watched); dialog && dialog->isModal())
            dialog->setWindowModality(Qt::NonModal);
        return false;
    }
    if (event->type() != QEvent::KeyPress && event->type() != QEvent::ShortcutOverride) return false;
    auto* widget = qobject_cast<QWidget*>(watched);
    if (!widget) return false;
    const int key = static_cast<QKeyEvent*>(event)->key();
    const bool inMainWindow = widget->window() == window_;
    const bool stops = (key == Qt::Key_Escape && (armed_ || inMainWindow)) || (key == Qt::Key_Space && armed_);
    if (!stops) return false;
    if (event->type() == QEvent::ShortcutOverride) {
        event->accept();  // no shortcut or line edit takes the key first: its KeyPress comes here
        return true;
    }
    stop_();
    return true;
}

}  // namespace heft::ui
