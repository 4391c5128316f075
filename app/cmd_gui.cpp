#include "app/commands.h"
#include "app/version.h"
#include "ui/gui_main.h"

namespace heft::app {

int runGui(int argc, char** argv) { return ui::runGuiApplication(argc, argv, versionReport()); }

}  // namespace heft::app
