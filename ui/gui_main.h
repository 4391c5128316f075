#pragma once
#include <string>
#include <vector>

namespace heft::ui {

// What `heft gui` was given (parsed by the command table, app/cmd_gui.cpp).
struct GuiOptions {
    std::vector<std::string> assignments;  // --set name=value, applied over the operator's saved settings
    std::string script, screenshots;       // --script FILE, --screenshot DIR
};

// Creates the QApplication and the main window; returns the application's exit code. program:
// argv[0]. aboutText: what Help > About shows (the versions `heft --version` prints).
int runGuiApplication(const GuiOptions& options, char* program, const std::string& aboutText);

}  // namespace heft::ui
