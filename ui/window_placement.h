#pragma once
// Where the window appears: a first start fills the work area (maximised by the window manager,
// so that its title bar and borders are inside the screen too; without one, the work area is the
// geometry); a later start restores the operator's layout, pulled back inside the work area when
// the screen is smaller than the one it was saved on.
class QWidget;

namespace heft::ui {

void showPlaced(QWidget& window, bool fillWorkArea);

// Moves and shrinks `window` so that its frame (title bar and borders included) lies inside its
// screen's work area; true when it had to.
bool keepFrameInsideWorkArea(QWidget& window);

}  // namespace heft::ui
