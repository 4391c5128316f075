#pragma once
#include <string>

namespace heft::ui {

// Creates the QApplication and the main window; returns the application's exit code. aboutText:
// what Help > About shows (the versions `heft --version` prints).
int runGuiApplication(int argc, char** argv, const std::string& aboutText);

}  // namespace heft::ui
