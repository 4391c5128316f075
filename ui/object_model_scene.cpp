#include "ui/object_model_scene.h"

#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/object_model.h"
#include "core/recog/recognition_params.h"

#include <QObject>

#include <map>
#include <set>

namespace heft::ui {

namespace {
// Hue by the snapshot's place in the session: red first, through yellow and green, violet last.
constexpr double kLastHue = 0.8;
QColor snapshotColour(int k, int snapshots) { return QColor::fromHsvF(kLastHue * k / double(std::max(1, snapshots - 1)), 0.85, 0.95); }
}  // namespace

QString objectModelLegend(const QString& object) {
    QString ramp;
    for (int k = 0; k < 5; ++k) ramp += QString("<span style='color:%1'>&#9632;</span>").arg(snapshotColour(k, 5).name());
    return QObject::tr("Model of '%1' in its own frame (origin at the gripper): features coloured by the snapshot they "
                       "came from, %2 first to last; white box: the gripper's origin, 1 cm. The next Start "
                       "(preview or session) shows the rig again.").arg(object.toHtmlEscaped(), ramp);
}

Scene3D objectModelScene(const QString& databasePath, const QString& object, const RecognitionParams& params, QString& summary) {
    db::ObjectDatabase database(databasePath.toStdString(), db::ObjectDatabase::Access::ReadOnly);
    db::ObjectFeatureSet set = database.objectFeatures();
    const std::string name = object.toStdString();
    int index = -1;
    for (size_t i = 0; i < set.objectNames.size(); ++i)
        if (set.objectNames[i] == name) index = int(i);
    if (index < 0) throw Error(databasePath.toStdString() + " holds no taught object '" + name + "'");
    // The snapshots in the order taken, before placement merges them into one view.
    std::map<int64_t, int> order;
    for (size_t r = 0; r < set.objectOf.size(); ++r)
        if (set.objectOf[r] == index) order.emplace(set.snapshotOf[r], 0);
    int k = 0;
    for (auto& [id, n] : order) n = k++;
    std::vector<int> snapshotOfRow(set.objectOf.size(), -1);
    for (size_t r = 0; r < set.objectOf.size(); ++r)
        if (set.objectOf[r] == index) snapshotOfRow[r] = order[set.snapshotOf[r]];
    std::map<int, ObjectModelReport> perObject;
    placeInObjectFrame(set, ObjectModelParams::from(params), &perObject);
    const ObjectModelReport report = perObject[index];  // this object's alone
    Scene3D scene;
    std::set<int64_t> points;
    const int snapshots = std::max(1, int(order.size()));
    // A feature this far from the gripper is no part of what it holds (a mislabelled one): shown,
    // it would shrink the model to a speck when the view fits everything. Counted in the summary.
    constexpr float kBeyondHeld_m = 0.25f;
    int farAway = 0;
    for (size_t r = 0; r < set.objectOf.size(); ++r) {
        if (set.objectOf[r] != index || !set.positions_m[r].allFinite()) continue;
        const auto& p = set.positions_m[r];
        if (report.placed > 0 && p.norm() > kBeyondHeld_m) {
            ++farAway;
            continue;
        }
        QColor c = snapshotColour(snapshotOfRow[r], snapshots);
        scene.points.push_back({QVector3D(p.x(), p.y(), p.z()), c});
        points.insert(set.pointOf[r]);
    }
    // The gripper's origin, as a small box: where the model's frame is.
    scene.boxes.push_back({QVector3D(-0.005f, -0.005f, -0.005f), QVector3D(0.005f, 0.005f, 0.005f), QColor(240, 240, 240)});
    summary = QObject::tr("'%1': %2 features of %3 physical points from %4 snapshots; %5 snapshots placed in the object's "
                          "frame by the gripper pose (%6 refined by the rigid fit, %7 features joined by descriptor; "
                          "%8 features more than 25 cm from the gripper not shown)%9%10")
                  .arg(object).arg(scene.points.size()).arg(points.size()).arg(order.size()).arg(report.placed)
                  .arg(report.refined).arg(report.merged).arg(farAway)
                  .arg(report.placed == 0 ? QObject::tr(": without gripper poses the points stay in each snapshot's camera frame") : QString())
                  .arg(report.grasps_registered + report.grasps_apart > 0
                           ? QObject::tr("; later grasps: %1 registered to the first by the points they share, %2 apart")
                                 .arg(report.grasps_registered).arg(report.grasps_apart)
                           : QString());
    return scene;
}

}  // namespace heft::ui
