#include "ui/scene_panel.h"

#include "core/teach/snapshot.h"
#include "ui/label_colours.h"
#include "ui/live_frame.h"
#include "ui/object_model_scene.h"
#include "ui/point_cloud_view.h"
#include "ui/scene_of_frame.h"

#include <QLabel>
#include <QVBoxLayout>

namespace heft::ui {

ScenePanel::ScenePanel(QWidget* parent) : QWidget(parent), cloud_(new PointCloudView(this)) {
    cloud_->setMinimumSize(240, 200);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(cloud_, 1);
    legend_ = new QLabel(this);
    legend_->setObjectName("legend3d");
    legend_->setWordWrap(true);
    legend_->setTextFormat(Qt::RichText);
    legend_->setText(liveLegend());
    layout->addWidget(legend_);
    pickInfo_ = new QLabel(tr("Click a point to see its feature; drag to rotate, wheel to zoom"), this);
    pickInfo_->setWordWrap(true);
    layout->addWidget(pickInfo_);
    connect(cloud_, &PointCloudView::picked, this, [this](int index) {
        if (!modelShown_) pickInfo_->setText(describePoint(index));  // a model's points are not the last frame's
    });
}

void ScenePanel::showFrame(const std::shared_ptr<const LiveFrame>& frame, const std::vector<QVector3D>& gripperPath) {
    lastFrame_ = frame;
    if (!modelShown_) cloud_->setScene(sceneOf(*frame, gripperPath));  // an object's model stays until the next start
}

void ScenePanel::showLive() {
    if (!modelShown_) return;
    modelShown_ = false;
    cloud_->resetView();
    legend_->setText(liveLegend());
    pickInfo_->setText(tr("Click a point to see its feature; drag to rotate, wheel to zoom"));
}

QString ScenePanel::showModel(const QString& database, const QString& object, const RecognitionParams& params) {
    QString summary;
    cloud_->setScene(objectModelScene(database, object, params, summary));
    cloud_->resetView();  // fitted to the model; the next live frame fits its own scene again
    modelShown_ = true;
    legend_->setText(objectModelLegend(object));
    pickInfo_->setText(summary);
    return summary;
}

QString ScenePanel::liveLegend() {
    auto swatch = [](int label, const QString& what) {
        return QString("<span style='color:%1'>&#9632;</span> %2").arg(labelColour(label).name(), what);
    };
    return tr("Preview: stereo features by depth (red near, blue far). Teaching: trajectory heads by label, "
              "%1, %2, %3, %4; white: the snapshot's features; yellow: the gripper's path. Blue box: the "
              "workspace; grey: the cameras; axes at the left camera, 10 cm: x red, y green, z blue (forward).")
        .arg(swatch(1, tr("object")), swatch(0, tr("arm")), swatch(2, tr("rejected")), swatch(-1, tr("not in a snapshot yet")));
}

QString ScenePanel::describePoint(int index) const {
    if (!lastFrame_ || index < 0) return {};
    const LiveFrame& f = *lastFrame_;
    auto xyz = [](const QVector3D& p) {
        return QString("(%1, %2, %3) m").arg(p.x(), 0, 'f', 3).arg(p.y(), 0, 'f', 3).arg(p.z(), 0, 'f', 3);
    };
    if (f.session.isEmpty()) {
        if (index >= f.features.size()) return {};
        const auto& p = f.features[index];
        return tr("stereo feature at (%1, %2) px, disparity %3 px, 3D %4")
            .arg(p.left.x(), 0, 'f', 1).arg(p.left.y(), 0, 'f', 1).arg(p.left.x() - p.right.x(), 0, 'f', 1)
            .arg(xyz(p.position_m));
    }
    if (index < f.tracks.size()) {
        const auto& t = f.tracks[index];
        return tr("trajectory %1 (%2 features) at %3; %4")
            .arg(t.id).arg(t.length).arg(xyz(t.head_m))
            .arg(t.why.isEmpty() ? tr("not in a snapshot yet") : t.why);
    }
    index -= int(f.tracks.size());
    if (index < f.snapshot.size())
        return tr("snapshot feature at %1, labelled %2").arg(xyz(f.snapshot[index].position_m))
            .arg(QString(featureLabelName(FeatureLabel(f.snapshot[index].label))));
    return {};
}

}  // namespace heft::ui
