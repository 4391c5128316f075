#include "ui/database_controller.h"

#include "core/db/object_database.h"
#include "ui/counted.h"
#include "ui/image_convert.h"
#include "ui/object_thumbnail.h"
#include "ui/user_paths.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>

#include <opencv2/imgcodecs.hpp>

#include <map>

namespace heft::ui {

DatabaseController::DatabaseController(QWidget* window) : QObject(window), window_(window) {
    // The database of the last run: an operator must not train into a new empty one unawares.
    path_ = new QLineEdit(QSettings().value("window/database", QDir(userDatabasesDir()).filePath("objects.heftdb")).toString(), window);
    connect(path_, &QLineEdit::textChanged, this, [this](const QString& path) {
        QSettings().setValue("window/database", path);
        emit pathChanged(path);
    });
}

QString DatabaseController::path() const { return path_->text(); }

QHBoxLayout* DatabaseController::makePathRow(QWidget* panel) {
    path_->setParent(panel);
    auto* browse = new QPushButton(tr("..."), panel);
    connect(browse, &QPushButton::clicked, this, [this] {
        QString f = QFileDialog::getSaveFileName(window_, tr("Object database"), path(), tr("Heft databases (*.heftdb)"), nullptr,
                                                 QFileDialog::DontConfirmOverwrite);
        if (!f.isEmpty()) open(f);
    });
    auto* row = new QHBoxLayout;
    row->addWidget(path_);
    row->addWidget(browse);
    return row;
}

void DatabaseController::addObjectList(QWidget* panel, QVBoxLayout* layout) {
    layout->addWidget(new QLabel(tr("Objects in the database:"), panel));
    objects_ = new QListWidget(panel);
    objects_->setIconSize(QSize(80, 60));
    layout->addWidget(objects_, 1);
    auto* rename = new QPushButton(tr("Rename..."), panel);
    auto* remove = new QPushButton(tr("Delete..."), panel);
    connect(rename, &QPushButton::clicked, this, [this] {
        if (selectedName().isEmpty()) return;
        bool ok = false;
        QString to = QInputDialog::getText(window_, tr("Rename object"), tr("New name:"), QLineEdit::Normal, selectedName(), &ok);
        if (ok) renameSelected(to);
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        if (selectedName().isEmpty()) return;
        if (QMessageBox::question(window_, tr("Delete object"),
                                  tr("Delete '%1' and all its snapshots from the database? This cannot be undone.").arg(selectedName())) ==
            QMessageBox::Yes)
            deleteSelected();
    });
    resume_ = new QPushButton(tr("Resume"), panel);
    resume_->setObjectName("resumeObject");
    resume_->setToolTip(tr("Teach more snapshots into the selected incomplete object (its stored snapshots are kept)"));
    resume_->setEnabled(false);
    connect(resume_, &QPushButton::clicked, this, &DatabaseController::resumeSelected);
    connect(objects_, &QListWidget::currentItemChanged, this, [this] { updateActions(); });
    auto* review = new QPushButton(tr("Review..."), panel);
    review->setObjectName("reviewObject");
    review->setToolTip(tr("Each snapshot's features over its image: override labels, drop snapshots"));
    connect(review, &QPushButton::clicked, this, &DatabaseController::reviewSelected);
    connect(objects_, &QListWidget::itemDoubleClicked, this, &DatabaseController::reviewSelected);
    // The object's all-aspect model in the 3D view, in its own frame (issue 22).
    auto* model = new QPushButton(tr("3D model"), panel);
    model->setObjectName("showObjectModel");
    model->setToolTip(tr("The object's features in its own frame (the gripper's), coloured by snapshot"));
    connect(model, &QPushButton::clicked, this, &DatabaseController::showSelectedModel);
    auto* actions = new QHBoxLayout;
    for (QPushButton* b : {resume_, review, rename, remove}) actions->addWidget(b);
    layout->addLayout(actions);
    // A row of its own: one more button beside the four would widen the panel past a 1280x800 dock.
    auto* views = new QHBoxLayout;
    views->addWidget(model);
    views->addStretch(1);
    layout->addLayout(views);
}

// Databases: new, open, the recent ones; quit.
void DatabaseController::addFileMenu(QMenuBar* bar) {
    QMenu* file = bar->addMenu(tr("&File"));
    auto* newDb = file->addAction(tr("&New database..."), QKeySequence::New, this, [this] {
        QString f = QFileDialog::getSaveFileName(window_, tr("New object database"), QDir(userDatabasesDir()).filePath("objects.heftdb"),
                                                 tr("Heft databases (*.heftdb)"));
        if (!f.isEmpty()) open(f);
    });
    newDb->setToolTip(tr("Choose where the next arm training creates a database"));
    file->addAction(tr("&Open database..."), QKeySequence::Open, this, [this] {
        QString f = QFileDialog::getOpenFileName(window_, tr("Open object database"), QFileInfo(path()).absolutePath(),
                                                 tr("Heft databases (*.heftdb);;All files (*)"));
        if (!f.isEmpty()) open(f);
    });
    file->addAction(tr("Open &server database..."), this, [this] {
        bool ok = false;
        const QString current = isServerDatabase(path()) ? path() : QString("postgresql://");
        QString uri = QInputDialog::getText(window_, tr("Open a PostgreSQL database"),
                                            tr("The lab's shared store, as a libpq URI (postgresql://user@host:port/dbname). "
                                               "The password comes from ~/.pgpass or PGPASSWORD, never from here."),
                                            QLineEdit::Normal, current, &ok)
                          .trimmed();
        if (ok && !uri.isEmpty()) open(uri);
    });
    recent_ = file->addMenu(tr("Recent databases"));
    connect(recent_, &QMenu::aboutToShow, this, &DatabaseController::fillRecent);
    fillRecent();
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, window_, &QWidget::close);
}

void DatabaseController::fillRecent() {
    recent_->clear();
    const QStringList recent = QSettings().value("window/recentDatabases").toStringList();
    for (const QString& p : recent) recent_->addAction(p, this, [this, p] { open(p); })->setEnabled(databaseExists(p));
    recent_->setEnabled(!recent.isEmpty());
}

void DatabaseController::open(const QString& p) {
    path_->setText(p);  // remembered as the window's database (textChanged)
    QStringList recent = QSettings().value("window/recentDatabases").toStringList();
    recent.removeAll(p);
    recent.prepend(p);
    constexpr int kRecentDatabases = 8;
    while (recent.size() > kRecentDatabases) recent.removeLast();
    QSettings().setValue("window/recentDatabases", recent);
    refresh();
    emit logged(databaseExists(p) ? tr("database %1").arg(p) : tr("new database %1: train the arm to create it").arg(p));
}

void DatabaseController::refresh() {
    objects_->clear();
    const QString p = path();
    hasArmDatabase_ = false;
    if (!databaseExists(p)) {
        objects_->addItem(tr("(no database yet: train the arm to create it)"));
        updateActions();
        emit refreshed();
        return;
    }
    try {
        QStringList names;
        db::ObjectDatabase database(p.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        db::DatabaseInfo info = database.info();
        objects_->addItem(info.armFeatures > 0 ? tr("arm database: %1 features").arg(info.armFeatures)
                                               : tr("no arm database yet: train the arm first"));
        hasArmDatabase_ = info.armFeatures > 0;
        auto thumbnails = database.thumbnails();
        for (const auto& o : info.perObject) names << QString::fromStdString(o.name);
        emit listed(names, p);
        // Objects learned from RGB-D views (paper 2) have no teaching session: their views instead.
        std::map<std::string, std::pair<int, cv::Mat>> rgbd;  // views, the first view's masked image
        if (info.rgbdViews > 0)
            for (auto& v : database.rgbdViews(true)) {
                auto& [views, image] = rgbd[v.object];
                if (views++ == 0) image = v.image;
            }
        for (const auto& o : info.perObject) {
            auto* item = new QListWidgetItem(objects_);
            item->setData(Qt::UserRole, QString::fromStdString(o.name));
            if (o.sessions == 0 && rgbd.count(o.name)) {
                const auto& [views, image] = rgbd.at(o.name);
                item->setText(tr("%1: %2 (RGB-D)").arg(QString::fromStdString(o.name), counted(views, tr("view"), tr("views"))));
                if (!image.empty())
                    item->setIcon(QIcon(QPixmap::fromImage(toQImage(image)).scaled(objects_->iconSize(), Qt::KeepAspectRatio,
                                                                                    Qt::SmoothTransformation)));
                continue;
            }
            item->setText(tr("%1: %2, %3").arg(QString::fromStdString(o.name), counted(o.snapshots, tr("snapshot"), tr("snapshots")),
                                               counted(o.objectFeatures, tr("object feature"), tr("object features"))));
            if (o.sessions > 0 && !database.taught(o.name)) {
                // A session stopped early: stored, but not an object recognition uses.
                item->setText(item->text() + tr(" (incomplete: Resume or Delete)"));
                item->setForeground(QColor(150, 150, 150));
                item->setToolTip(tr("Its teaching session was stopped before the motion ended: Resume teaches more "
                                    "snapshots into it, Delete removes it"));
                item->setData(kIncompleteRole, true);
            }
            if (auto it = thumbnails.find(o.name); it != thumbnails.end()) {
                // A half-size decode (a quarter of a full image's cost), cut to the object, filling the icon.
                cv::Mat small = database.snapshotImage(it->second.snapshotId, cv::IMREAD_REDUCED_COLOR_2);
                const double scale = small.empty() || it->second.imageSize.width <= 0
                                         ? 2.0 : double(it->second.imageSize.width) / small.cols;
                if (!small.empty())
                    item->setIcon(QIcon(QPixmap::fromImage(objectThumbnail(toQImage(small), it->second.objectBox_px, scale)
                                                               .scaled(objects_->iconSize(), Qt::KeepAspectRatio, Qt::SmoothTransformation))));
            }
        }
    } catch (const std::exception& e) {
        objects_->addItem(QString::fromStdString(e.what()));
    }
    updateActions();
    emit refreshed();
}

void DatabaseController::setBusy(bool busy) {
    busy_ = busy;
    updateActions();
}

QString DatabaseController::selectedName() const {
    auto* item = objects_ ? objects_->currentItem() : nullptr;
    return item ? item->data(Qt::UserRole).toString() : QString();
}

void DatabaseController::updateActions() {
    if (!resume_) return;
    auto* item = objects_->currentItem();
    const bool object = !selectedName().isEmpty();
    const bool incomplete = object && item->data(kIncompleteRole).toBool();
    // A taught object can be taught again in another grasp: the faces the fingers hid are seen
    // whole, and the recognizer registers the new session's model to the object's.
    resume_->setText(object && !incomplete ? tr("Add a grasp") : tr("Resume"));
    resume_->setToolTip(object && !incomplete
                            ? tr("Teach the selected object again, gripped another way (simulated rig: the next "
                                 "quarter turn, then tipped on its side, or as sim.grasp_yaw_deg and sim.grasp_pitch_deg hold it when set); "
                                 "its stored sessions are kept "
                                 "and the new one joins its all-aspect model")
                            : tr("Teach more snapshots into the selected incomplete object (its stored snapshots are kept)"));
    resume_->setEnabled(object && hasArmDatabase_ && !busy_);
}

bool DatabaseController::editSelected(const std::function<QString(db::ObjectDatabase&, const std::string&)>& edit) {
    const QString name = selectedName();
    if (name.isEmpty() || (actions_.mayEdit && !actions_.mayEdit())) return false;
    try {
        db::ObjectDatabase database(path().toStdString(), db::ObjectDatabase::Access::ReadWrite);
        emit said(edit(database, name.toStdString()));
    } catch (const std::exception& e) {
        emit failed(QString::fromStdString(e.what()));
        return false;
    }
    refresh();
    return true;
}

bool DatabaseController::renameSelected(const QString& to) {
    return editSelected([&](db::ObjectDatabase& database, const std::string& from) {
        database.renameObject(from, to.trimmed().toStdString());
        return tr("renamed '%1' to '%2'").arg(QString::fromStdString(from), to.trimmed());
    });
}

bool DatabaseController::deleteSelected() {
    return editSelected([](db::ObjectDatabase& database, const std::string& name) {
        database.deleteObject(name);
        return tr("deleted '%1'").arg(QString::fromStdString(name));
    });
}

bool DatabaseController::reviewSelected() {
    const QString name = selectedName();
    return !name.isEmpty() && actions_.review && actions_.review(name);
}

bool DatabaseController::showSelectedModel() {
    const QString name = selectedName();
    return !name.isEmpty() && actions_.showModel && actions_.showModel(name);
}

bool DatabaseController::resumeSelected() {
    const QString name = selectedName();
    if (name.isEmpty() || busy_ || !hasArmDatabase_ || !actions_.resume) return false;
    return actions_.resume(name, objects_->currentItem()->data(kIncompleteRole).toBool());
}

}  // namespace heft::ui
