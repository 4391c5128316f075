#include "ui/user_paths.h"

#include <QCoreApplication>
#include <QDir>
#include <QSettings>
#include <QStandardPaths>

namespace heft::ui {

void setApplicationIdentity() {
    QCoreApplication::setOrganizationName("heft");
    QCoreApplication::setApplicationName("heft");
}

QString userDataDir() {
    // GenericDataLocation + "heft", not AppDataLocation (which nests organisation/application).
    return QDir(QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation)).filePath("heft");
}

QString userDatabasesDir() { return QDir(userDataDir()).filePath("databases"); }
QString userRecordingsDir() { return QDir(userDataDir()).filePath("recordings"); }
QString userSettingsFile() { return QSettings().fileName(); }

}  // namespace heft::ui
