#include "ui/rgbd_panel.h"
#include "ui/compact_form.h"

#include "ui/counted.h"

#include "ui/background.h"

#include "core/db/object_database.h"
#include "core/rgbd/rgbd_database.h"
#include "hw/rgbd/rgbd_sim.h"
#include "hw/settings.h"
#include "ui/image_convert.h"

#include <opencv2/imgproc.hpp>

#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>


namespace heft::ui {

namespace {
QColor clusterColour(int i) { return QColor::fromHsv((i * 67) % 360, 230, 255); }
}  // namespace

RgbdPanel::RgbdPanel(hw::Settings& settings, QWidget* parent) : QWidget(parent), settings_(settings) {
    setObjectName("rgbdPanel");
    auto* layout = new QVBoxLayout(this);
    auto* form = compactForm();
    auto* objectRow = new QHBoxLayout;
    object_ = new QSpinBox(this);
    object_->setRange(0, 59);
    captureObject_ = new QPushButton(tr("Capture one object"), this);
    captureObject_->setObjectName("rgbdCaptureObject");
    objectRow->addWidget(object_);
    objectRow->addWidget(captureObject_);
    auto* sceneRow = new QHBoxLayout;
    scene_ = new QSpinBox(this), count_ = new QSpinBox(this);
    scene_->setRange(0, 9999), count_->setRange(1, 10), count_->setValue(4);
    count_->setSuffix(tr(" objects"));
    captureScene_ = new QPushButton(tr("Capture a scene"), this);
    captureScene_->setObjectName("rgbdCaptureScene");
    sceneRow->addWidget(scene_);
    sceneRow->addWidget(count_);
    sceneRow->addWidget(captureScene_);
    form->addRow(tr("Simulated object"), objectRow);
    form->addRow(tr("Simulated scene"), sceneRow);
    layout->addLayout(form);
    view_ = new QLabel(this);
    view_->setObjectName("rgbdView");
    view_->setMinimumSize(240, 180);
    view_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);  // the drawn pixmap must not set the panel's minimum
    view_->setAlignment(Qt::AlignCenter);
    view_->setText(tr("Capture the table top: its objects are cut out of the depth cloud and shown over the camera image"));
    view_->setWordWrap(true);
    layout->addWidget(view_, 1);
    table_ = new QTableWidget(0, 4, this);
    table_->setObjectName("rgbdClusters");
    table_->setHorizontalHeaderLabels({tr("Cluster"), tr("Points, position (m)"), tr("Recognised as"), tr("Name to learn")});
    table_->horizontalHeader()->setStretchLastSection(true);
    layout->addWidget(table_);
    auto* buttons = new QHBoxLayout;
    learn_ = new QPushButton(tr("Learn the named clusters"), this);
    learn_->setObjectName("rgbdLearn");
    recognize_ = new QPushButton(tr("Recognise"), this);
    recognize_->setObjectName("rgbdRecognize");
    buttons->addWidget(learn_);
    buttons->addWidget(recognize_);
    layout->addLayout(buttons);

    connect(captureObject_, &QPushButton::clicked, this, [this] { captureSimulatedObject(object_->value()); });
    connect(captureScene_, &QPushButton::clicked, this, [this] { captureSimulatedScene(scene_->value(), count_->value()); });
    connect(learn_, &QPushButton::clicked, this, [this] { learnNamed(database_); });
    connect(recognize_, &QPushButton::clicked, this, [this] { recognize(database_); });
}

RgbdPanel::~RgbdPanel() = default;  // a capture still running finishes on its own thread, its result dropped

void RgbdPanel::say(const QString& m) {
    message_ = m;
    emit messageChanged(m);
}

void RgbdPanel::startCapture(std::function<RgbdFrame(std::string&)> make) {
    if (busy_) return;
    busy_ = true;
    captureObject_->setEnabled(false), captureScene_->setEnabled(false);
    say(tr("capturing and extracting ..."));
    ExtractParams extract = settings_.extract;
    RgbdFeatureParams features = settings_.rgbd;
    auto frame = std::make_shared<RgbdFrame>();
    auto seg = std::make_shared<RgbdSegmentation>();
    auto error = std::make_shared<QString>();
    auto source = std::make_shared<std::string>();
    runInBackground(this, [make, extract, features, frame, seg, error, source] {
        try {
            *frame = make(*source);
            *seg = segmentObjects(*frame, extract, features);
        } catch (const std::exception& e) {
            *error = QString::fromStdString(e.what());
        }
    }, [this, frame, seg, error, source] {
        captureObject_->setEnabled(true), captureScene_->setEnabled(true);
        if (!error->isEmpty()) {
            say(tr("capture failed: %1").arg(*error));
        } else {
            frame_ = frame, segmentation_ = seg;
            showSegmentation();
            say(tr("%1: %2 clusters on the table (extraction %3 ms, features %4 ms)")
                    .arg(QString::fromStdString(*source)).arg(seg->segments.size())
                    .arg(seg->extract_ms, 0, 'f', 0).arg(seg->features_ms, 0, 'f', 0));
        }
        busy_ = false;
    });
}

void RgbdPanel::captureSimulatedObject(int k) {
    hw::sim::RgbdSimParams p = settings_.rgbdSim;
    unsigned seed = unsigned(settings_.sim.seed);
    startCapture([p, seed, k](std::string& source) {
        hw::sim::RgbdSimulator sim(p, seed);
        if (k >= int(sim.objects().size())) throw std::runtime_error("the simulated set has " + std::to_string(sim.objects().size()) + " objects");
        source = "simulated object " + std::to_string(k) + " (" + sim.objects()[size_t(k)].name + ")";
        return sim.capture(sim.trainingScene(k, seed * 7919u + unsigned(k)), seed * 131u + 17u).frame();
    });
}

void RgbdPanel::captureSimulatedScene(int scene, int objects) {
    hw::sim::RgbdSimParams p = settings_.rgbdSim;
    unsigned seed = unsigned(settings_.sim.seed);
    startCapture([p, seed, scene, objects](std::string& source) {
        hw::sim::RgbdSimulator sim(p, seed);
        source = "simulated scene " + std::to_string(scene);
        return sim.capture(sim.clutteredScene(objects, seed * 104729u + unsigned(scene)), seed * 131u + 17u).frame();
    });
}

void RgbdPanel::showSegmentation() {
    QImage base = toQImage(frame_->image).convertToFormat(QImage::Format_RGB32);
    overlay_ = base;
    QPainter p(&overlay_);
    table_->setRowCount(0);
    rowSegment_.clear();
    QFont f = p.font();
    f.setPointSize(28);
    f.setBold(true);
    p.setFont(f);
    for (size_t i = 0; i < segmentation_->segments.size(); ++i) {
        const RgbdSegment& s = segmentation_->segments[i];
        QColor c = clusterColour(int(i));
        int row = table_->rowCount();
        table_->insertRow(row);
        rowSegment_.push_back(int(i));
        const auto& q = s.cluster.centroid;
        table_->setItem(row, 0, new QTableWidgetItem(QString::number(row + 1)));
        table_->item(row, 0)->setBackground(c);
        table_->setItem(row, 1, new QTableWidgetItem(tr("%1 at (%2, %3, %4)%5").arg(s.cluster.points)
                                                         .arg(q.x(), 0, 'f', 3).arg(q.y(), 0, 'f', 3).arg(q.z(), 0, 'f', 3)
                                                         .arg(s.problem.empty() ? QString() : " - " + QString::fromStdString(s.problem))));
        table_->setItem(row, 2, new QTableWidgetItem("-"));
        table_->setItem(row, 3, new QTableWidgetItem(QString()));
        for (int k = 0; k < 3; ++k) table_->item(row, k)->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
        if (s.mask.mask.empty()) continue;
        // The mask tinted in the cluster's colour, its outline, and its number.
        QImage tint(overlay_.size(), QImage::Format_ARGB32);
        tint.fill(Qt::transparent);
        for (int y = 0; y < s.mask.mask.rows; ++y) {
            const uint8_t* m = s.mask.mask.ptr<uint8_t>(y);
            QRgb* t = reinterpret_cast<QRgb*>(tint.scanLine(y));
            for (int x = 0; x < s.mask.mask.cols; ++x)
                if (m[x]) t[x] = qRgba(c.red(), c.green(), c.blue(), 90);
        }
        p.drawImage(0, 0, tint);
        p.setPen(QPen(c, 4));
        p.setBrush(Qt::NoBrush);
        p.drawRect(s.mask.box.x, s.mask.box.y, s.mask.box.width, s.mask.box.height);
        p.drawText(s.mask.box.x + 8, s.mask.box.y + 40, QString::number(row + 1));
    }
    p.end();
    view_->setPixmap(QPixmap::fromImage(overlay_).scaled(view_->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

int RgbdPanel::clusterCount() const { return table_->rowCount(); }

void RgbdPanel::setClusterName(int row, const QString& name) {
    if (row >= 0 && row < table_->rowCount()) table_->item(row, 3)->setText(name);
}

QString RgbdPanel::recognizedAs(int row) const {
    return row >= 0 && row < table_->rowCount() ? table_->item(row, 2)->text() : QString();
}

int RgbdPanel::learnNamed(const QString& database) {
    if (!segmentation_) {
        say(tr("capture the table top first"));
        return -1;
    }
    try {
        db::ObjectDatabase db(database.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        int learned = 0;
        for (int row = 0; row < table_->rowCount(); ++row) {
            QString name = table_->item(row, 3)->text().trimmed();
            if (name.isEmpty()) continue;
            const RgbdSegment& s = segmentation_->segments[size_t(rowSegment_[size_t(row)])];
            if (!s.problem.empty()) {
                say(tr("cluster %1 cannot be learned: %2").arg(row + 1).arg(QString::fromStdString(s.problem)));
                return -1;
            }
            db.addRgbdView(rgbdViewRecord(s, frame_->image, name.toStdString(), "window: RGB-D capture",
                                          settings_.rgbd.orientation));
            ++learned;
        }
        say(learned ? tr("learned %1 into %2").arg(counted(learned, tr("object"), tr("objects"))).arg(database)
                    : tr("name the clusters to learn in the last column first"));
        if (learned) emit objectsLearned(learned);
        return learned;
    } catch (const std::exception& e) {
        say(tr("nothing learned: %1").arg(QString::fromStdString(e.what())));
        return -1;
    }
}

bool RgbdPanel::recognize(const QString& database) {
    if (!segmentation_) {
        say(tr("capture the table top first"));
        return false;
    }
    try {
        db::ObjectDatabase db(database.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        RgbdClassifier classifier = rgbdClassifierOf(db, settings_.rgbd);
        for (int row = 0; row < table_->rowCount(); ++row) {
            const RgbdSegment& s = segmentation_->segments[size_t(rowSegment_[size_t(row)])];
            if (!s.problem.empty()) continue;
            RgbdMatch m = classifier.classify(s.view, RgbdFeature::Fused);
            table_->item(row, 2)->setText(tr("%1 (%2)").arg(QString::fromStdString(classifier.names()[size_t(m.object)]))
                                              .arg(m.similarity, 0, 'f', 2));
        }
        say(tr("recognised %1 clusters with %2 known objects").arg(table_->rowCount()).arg(classifier.names().size()));
        return true;
    } catch (const std::exception& e) {
        say(tr("recognition failed: %1").arg(QString::fromStdString(e.what())));
        return false;
    }
}

}  // namespace heft::ui
