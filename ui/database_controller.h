#pragma once
// The window's database: its path (a file or a server's URI), the recent ones, the list of its
// objects with their icons, and what the operator does with the selected object (rename, delete,
// review its snapshots, show its model, resume or regrasp it). The window wires the signals to
// its log and status bar, and says how an object is reviewed, shown or resumed.
#include <QObject>
#include <QString>
#include <QStringList>

#include <functional>
#include <string>

class QHBoxLayout;
class QLineEdit;
class QListWidget;
class QMenu;
class QMenuBar;
class QPushButton;
class QVBoxLayout;
class QWidget;

namespace heft::db { class ObjectDatabase; }

namespace heft::ui {

class DatabaseController : public QObject {
    Q_OBJECT
public:
    explicit DatabaseController(QWidget* window);
    QHBoxLayout* makePathRow(QWidget* panel);                 // the path and its browse button
    void addObjectList(QWidget* panel, QVBoxLayout* layout);  // the list and the selected object's buttons
    void addFileMenu(QMenuBar* bar);                          // new, open, server, recent; quit
    QString path() const;
    QLineEdit* pathEdit() const { return path_; }
    QListWidget* objectList() const { return objects_; }
    bool hasArmDatabase() const { return hasArmDatabase_; }
    void setBusy(bool busy);  // the selected object's actions wait while a session runs
    // How the window reviews, shows or resumes an object (incomplete: its session was stopped).
    struct Actions {
        std::function<bool(const QString& object)> review, showModel;
        std::function<bool(const QString& object, bool incomplete)> resume;
        std::function<bool()> mayEdit;  // not while a session writes
    };
    void setActions(Actions actions) { actions_ = std::move(actions); }

public slots:
    void refresh();
    void open(const QString& path);  // the window's database, first among the recent ones
    bool renameSelected(const QString& to);
    bool deleteSelected();
    bool reviewSelected();
    bool showSelectedModel();
    bool resumeSelected();

signals:
    void pathChanged(const QString& path);
    void listed(const QStringList& objects, const QString& path);  // a database read: its objects
    void refreshed();                                              // after each refresh, read or not
    void said(const QString& line);    // what was done: the log and the status bar
    void failed(const QString& why);   // what was refused: the log, the status bar and the last message
    void logged(const QString& line);  // the log only

private:
    static constexpr int kIncompleteRole = Qt::UserRole + 1;  // on an item: its session was interrupted
    QString selectedName() const;
    void updateActions();
    void fillRecent();
    bool editSelected(const std::function<QString(db::ObjectDatabase&, const std::string&)>& edit);
    QWidget* window_;
    QLineEdit* path_ = nullptr;
    QListWidget* objects_ = nullptr;
    QPushButton* resume_ = nullptr;
    QMenu* recent_ = nullptr;
    bool hasArmDatabase_ = false, busy_ = false;
    Actions actions_;
};

}  // namespace heft::ui
