#include "ui/user_paths.h"

#include "core/db/sql_connection.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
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

QString folderBeside(const QString& file) {
    if (!file.isEmpty()) {
        const QFileInfo info(file);
        if (info.isDir()) return info.absoluteFilePath();
        if (info.absoluteDir().exists()) return info.absolutePath();
    }
    return userDatabasesDir();
}

QString pathBeside(const QString& file, const QString& name) { return QDir(folderBeside(file)).filePath(name); }

bool isServerDatabase(const QString& database) { return db::isServerUri(database.toStdString()); }

bool databaseExists(const QString& database) { return isServerDatabase(database) || QFileInfo::exists(database); }

}  // namespace heft::ui
