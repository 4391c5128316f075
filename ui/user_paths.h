#pragma once
// Where Heft keeps a user's files, by the XDG conventions (QStandardPaths): databases and
// recordings under the data location (~/.local/share/heft), settings under the config location
// (~/.config/heft/heft.conf). One definition for the window and the commands.
#include <QString>

namespace heft::ui {

// Sets the organisation and application names every QSettings and QStandardPaths lookup uses.
void setApplicationIdentity();
QString userDataDir();       // ~/.local/share/heft
QString userDatabasesDir();  // ~/.local/share/heft/databases
QString userRecordingsDir(); // ~/.local/share/heft/recordings
QString userSettingsFile();  // ~/.config/heft/heft.conf

// Where a file dialog opens: the folder of `file` (a database, a test set) when it names one that
// exists, else the user's databases folder; never the working directory the window was started in.
QString folderBeside(const QString& file);
// `name` in that folder: a save dialog's suggestion.
QString pathBeside(const QString& file, const QString& name);

// A database the window can open: an SQLite file that exists, or a PostgreSQL server's URI
// (postgresql://...; whether the server answers is the connection's to say).
bool databaseExists(const QString& database);
bool isServerDatabase(const QString& database);

}  // namespace heft::ui
