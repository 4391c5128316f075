#pragma once
// A GUI test's own settings and data folders (XDG), so that the operator's saved layout, database
// path and recent databases neither decide what the test sees nor get changed by it; and no modal
// dialogs. Make one in main(), before the QApplication.
#include <QTemporaryDir>

namespace heft::test {

struct IsolatedHome {
    QTemporaryDir dir;
    IsolatedHome() {
        qputenv("XDG_CONFIG_HOME", dir.filePath("config").toUtf8());
        qputenv("XDG_DATA_HOME", dir.filePath("data").toUtf8());
        qputenv("HEFT_NO_DIALOGS", "1");
    }
};

}  // namespace heft::test
