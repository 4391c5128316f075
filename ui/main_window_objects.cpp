// The main window's object list: the database's objects with their icons, and what the operator
// does with the selected one (rename, delete, show its model in 3D, review its snapshots).
#include "ui/main_window.h"

#include "core/db/object_database.h"
#include "hw/settings.h"
#include "ui/counted.h"
#include "ui/image_convert.h"
#include "ui/labelling_panel.h"
#include "ui/object_model_scene.h"
#include "ui/object_thumbnail.h"
#include "ui/point_cloud_view.h"
#include "ui/snapshot_review.h"
#include "ui/live_engine.h"
#include "ui/user_paths.h"

#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>

#include <opencv2/imgcodecs.hpp>

#include <map>

namespace heft::ui {

void MainWindow::refreshDatabase() {
    objects_->clear();
    QString path = database_->text();
    hasArmDatabase_ = false;
    teachButton_->setEnabled(false);
    if (!databaseExists(path)) {
        objects_->addItem(tr("(no database yet: train the arm to create it)"));
        return;
    }
    try {
        db::ObjectDatabase database(path.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        db::DatabaseInfo info = database.info();
        objects_->addItem(info.armFeatures > 0 ? tr("arm database: %1 features").arg(info.armFeatures)
                                               : tr("no arm database yet: train the arm first"));
        hasArmDatabase_ = info.armFeatures > 0;
        teachButton_->setEnabled(hasArmDatabase_ && !busy_);
        auto thumbnails = database.thumbnails();
        QStringList names;
        for (const auto& o : info.perObject) names << QString::fromStdString(o.name);
        labelling_->setKnownObjects(names);
        labelling_->setTeachingDatabase(path);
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
}

void MainWindow::updateObjectActions() {
    auto* item = objects_->currentItem();
    const bool object = item && !item->data(Qt::UserRole).toString().isEmpty();
    const bool incomplete = object && item->data(kIncompleteRole).toBool();
    // A taught object can be taught again in another grasp: the faces the fingers hid are seen
    // whole, and the recognizer registers the new session's model to the object's.
    resumeButton_->setText(object && !incomplete ? tr("Add a grasp") : tr("Resume"));
    resumeButton_->setToolTip(object && !incomplete
                                  ? tr("Teach the selected object again, gripped another way (simulated rig: the next "
                                       "quarter turn, then tipped on its side, or as sim.grasp_yaw_deg and sim.grasp_pitch_deg hold it when set); "
                                       "its stored sessions are kept "
                                       "and the new one joins its all-aspect model")
                                  : tr("Teach more snapshots into the selected incomplete object (its stored snapshots are kept)"));
    resumeButton_->setEnabled(object && hasArmDatabase_ && !busy_);
}

bool MainWindow::editSelected(const std::function<QString(db::ObjectDatabase&, const std::string&)>& edit) {
    auto* item = objects_->currentItem();
    QString name = item ? item->data(Qt::UserRole).toString() : QString();
    if (name.isEmpty() || engine_->running()) return false;
    try {
        db::ObjectDatabase database(database_->text().toStdString(), db::ObjectDatabase::Access::ReadWrite);
        const QString done = edit(database, name.toStdString());
        log(done), showStatus(done);  // the status bar says what was done last, not an older stop
        emergencyStopped_ = false;
    } catch (const std::exception& e) {
        lastMessage_ = QString::fromStdString(e.what());
        log(lastMessage_), showStatus(lastMessage_);
        return false;
    }
    refreshDatabase();
    return true;
}

bool MainWindow::renameSelected(const QString& to) {
    return editSelected([&](db::ObjectDatabase& database, const std::string& from) {
        database.renameObject(from, to.trimmed().toStdString());
        return tr("renamed '%1' to '%2'").arg(QString::fromStdString(from), to.trimmed());
    });
}

bool MainWindow::deleteSelected() {
    return editSelected([](db::ObjectDatabase& database, const std::string& name) {
        database.deleteObject(name);
        return tr("deleted '%1'").arg(QString::fromStdString(name));
    });
}

bool MainWindow::showSelectedModel() {
    auto* item = objects_->currentItem();
    QString name = item ? item->data(Qt::UserRole).toString() : QString();
    if (name.isEmpty()) return false;
    try {
        QString summary;
        cloud_->setScene(objectModelScene(database_->text(), name, settings_.recog, summary));
        cloud_->resetView();  // fitted to the model; the next live frame fits its own scene again
        modelShown_ = true;
        legend3d_->setText(objectModelLegend(name));
        pickInfo_->setText(summary);
        if (auto* dock = findChild<QDockWidget*>("dock3d")) dock->show(), dock->raise();
        log(summary), showStatus(summary);
        return true;
    } catch (const std::exception& e) {
        lastMessage_ = QString::fromStdString(e.what());
        log(lastMessage_), showStatus(lastMessage_);
        return false;
    }
}

bool MainWindow::reviewSelected() {
    auto* item = objects_->currentItem();
    QString name = item ? item->data(Qt::UserRole).toString() : QString();
    if (name.isEmpty()) return false;
    if (!review_->load(database_->text(), name)) {
        lastMessage_ = review_->message();
        log(lastMessage_), showStatus(lastMessage_);
        return false;
    }
    reviewDock_->show(), reviewDock_->raise();
    log(review_->message());
    return true;
}

}  // namespace heft::ui
