#include "ui/gui_main.h"
#include "ui/window_placement.h"

#include "core/error.h"
#include "hw/settings.h"
#include "ui/gui_script.h"
#include "ui/main_window.h"
#include "ui/point_cloud_view.h"
#include "ui/settings_panel.h"
#include "ui/user_paths.h"

#include <QApplication>
#include <QMessageBox>
#include <QScreen>

#include <iostream>

namespace heft::ui {

int runGuiApplication(const GuiOptions& options, char* program, const std::string& aboutText) {
    hw::Settings settings;
    setApplicationIdentity();
    SettingsPanel::restoreSaved(settings);  // what the operator set last time; --set wins
    // `heft gui --set name=value ...`: the same parameters as the headless commands.
    const QString script = QString::fromStdString(options.script), screenshots = QString::fromStdString(options.screenshots);
    try {
        settings.registry().setAssignments(options.assignments);  // all or nothing, rules checked after all
        settings.validate();
    } catch (const heft::Error& e) {
        std::cerr << "heft gui: error: " << e.what() << '\n';
        return 2;
    }
    int qargc = 1;
    char* qargv[] = {program, nullptr};
    PointCloudView::setDefaultSurfaceFormat();  // before the QApplication (VTK needs OpenGL 3.2 core)
    QApplication app(qargc, qargv);
    MainWindow window(settings);
    window.setAboutText(QString::fromStdString(aboutText));
    // A first start (or a script's screenshots) fills the work area; later starts restore the
    // operator's layout.
    showPlaced(window, !window.restoredLayout() || !script.isEmpty());
    if (script.isEmpty()) return app.exec();
    qputenv("HEFT_NO_DIALOGS", "1");  // unattended: messages go to the log and stderr
    try {
        GuiScript run(window, script, screenshots);
        QObject::connect(&run, &GuiScript::finished, &app, [&](int code) { app.exit(code); });
        run.start();
        return app.exec();
    } catch (const heft::Error& e) {
        std::cerr << "heft gui: error: " << e.what() << '\n';
        return 2;
    }
}

}  // namespace heft::ui
