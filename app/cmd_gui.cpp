#include "app/command_args.h"
#include "app/commands.h"
#include "app/version.h"
#include "ui/gui_main.h"

namespace heft::app {

// Its options through the command table like every command's (an unknown one is refused there).
int runGui(int argc, char** argv) {
    Args args = argsFor("gui", argc, argv);
    ui::GuiOptions options;
    options.assignments = args.assignments();
    options.script = args.get("script", "");
    options.screenshots = args.get("screenshot", "");
    return ui::runGuiApplication(options, argv[0], versionReport());
}

}  // namespace heft::app
