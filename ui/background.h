#pragma once
// The window's one way to run work off the GUI thread: `work` on a thread of its own, then `done`
// on the GUI thread, skipped when `owner` was destroyed meanwhile (the window may close while a
// comparison or a refinement runs). `work` catches its own exceptions and leaves its result where
// `done` finds it (a shared_ptr both capture).
#include <QObject>

#include <functional>

namespace heft::ui {

void runInBackground(QObject* owner, std::function<void()> work, std::function<void()> done);

}  // namespace heft::ui
