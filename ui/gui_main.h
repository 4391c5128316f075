#pragma once

namespace heft::ui {

// Creates the QApplication and the main window; returns the application's exit code.
int runGuiApplication(int argc, char** argv);

}  // namespace heft::ui
