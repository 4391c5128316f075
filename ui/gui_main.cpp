#include "ui/gui_main.h"

#include "core/error.h"
#include "hw/settings.h"
#include "ui/main_window.h"
#include "ui/point_cloud_view.h"
#include "ui/settings_panel.h"

#include <QApplication>
#include <QMessageBox>

#include <cstring>
#include <iostream>

namespace heft::ui {

int runGuiApplication(int argc, char** argv) {
    hw::Settings settings;
    QCoreApplication::setOrganizationName("heft");
    QCoreApplication::setApplicationName("heft");
    SettingsPanel::restoreSaved(settings);  // what the operator set last time; --set wins
    // `heft gui --set name=value ...`: the same parameters as the headless commands.
    try {
        for (int i = 1; i < argc; ++i)
            if (!std::strcmp(argv[i], "--set") && i + 1 < argc) settings.registry().setAssignment(argv[++i]);
    } catch (const heft::Error& e) {
        std::cerr << "heft gui: error: " << e.what() << '\n';
        return 2;
    }
    int qargc = 1;
    PointCloudView::setDefaultSurfaceFormat();  // before the QApplication (VTK needs OpenGL 3.2 core)
    QApplication app(qargc, argv);
    MainWindow window(settings);
    window.resize(1300, 560);
    window.show();
    return app.exec();
}

}  // namespace heft::ui
