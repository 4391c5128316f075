#pragma once
// The one control that must always work (issue 40). EMERGENCY STOP sits in the menu bar's corner,
// outside every toolbar, so no context menu hides it and nothing beside it moves it. The keys
// are an application-wide event filter, not window shortcuts: Esc stops from anywhere in the
// main window, and while a session or an arm motion runs Esc and the space bar stop whatever has
// the focus (a text field, a dialog). While one runs, a dialog that would be modal opens
// non-modal, so the button stays clickable behind it; the stop itself runs at once on the GUI
// thread.
#include <QObject>

#include <functional>

class QMainWindow;
class QPushButton;

namespace heft::ui {

class EmergencyStop : public QObject {
    Q_OBJECT
public:
    EmergencyStop(QMainWindow* window, std::function<void()> stop);
    ~EmergencyStop() override;
    QPushButton* button() const { return button_; }
    // A session or an arm motion runs: the space bar stops too, and no dialog blocks the window.
    void setArmed(bool armed) { armed_ = armed; }
    bool armed() const { return armed_; }

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    QMainWindow* window_;
    QPushButton* button_;
    std::function<void()> stop_;
    bool armed_ = false;
    bool pressHandled_ = false;  // a mouse press already stopped: its pressed() signal does not again
};

}  // namespace heft::ui
