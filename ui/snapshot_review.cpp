#include "ui/snapshot_review.h"

#include "ui/counted.h"

#include "core/db/object_database.h"
#include "ui/image_convert.h"
#include "ui/image_fit.h"
#include "ui/label_colours.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QToolTip>
#include <QVBoxLayout>

#include <opencv2/imgcodecs.hpp>

namespace heft::ui {

namespace {

int nextLabel(int label) {  // object -> background -> arm -> object
    switch (label) {
        case 1: return 2;
        case 2: return 0;
        default: return 1;
    }
}

}  // namespace

SnapshotReview::SnapshotReview(QWidget* parent) : QWidget(parent) {
    auto* layout = new QHBoxLayout(this);
    list_ = new QListWidget(this);
    list_->setObjectName("snapshotList");
    list_->setViewMode(QListView::IconMode);
    list_->setIconSize(QSize(120, 90));
    list_->setFlow(QListView::TopToBottom);
    list_->setWrapping(false);
    list_->setMinimumWidth(90);
    list_->setMaximumWidth(160);
    layout->addWidget(list_);
    auto* right = new QVBoxLayout;
    canvas_ = new SnapshotCanvas(this);
    summary_ = new QLabel(tr("Teach an object, or pick one in the database list and press Review"), this);
    summary_->setWordWrap(true);
    auto* buttons = new QHBoxLayout;
    drop_ = new QPushButton(tr("Drop snapshot"), this);
    drop_->setObjectName("dropSnapshot");
    save_ = new QPushButton(tr("Save review"), this);
    save_->setObjectName("saveReview");
    discard_ = new QPushButton(tr("Discard changes"), this);
    drop_->setShortcut(Qt::Key_Delete);
    save_->setShortcut(QKeySequence::Save);
    // Above the snapshot, two rows: on a small screen the dock scrolls, and its foot is what a
    // scrolled panel hides first; Save stays in view in a narrow dock.
    buttons->addWidget(drop_);
    buttons->addStretch(1);
    auto* commit = new QHBoxLayout;
    commit->addWidget(discard_);
    commit->addWidget(save_);
    commit->addStretch(1);
    right->addLayout(commit);
    right->addLayout(buttons);
    right->addWidget(canvas_, 1);
    right->addWidget(summary_);
    layout->addLayout(right, 1);
    connect(list_, &QListWidget::currentRowChanged, this, [this] { refreshCurrent(); });
    connect(canvas_, &SnapshotCanvas::clicked, this, [this](QPointF at) { cycleLabelAt(at); });
    connect(drop_, &QPushButton::clicked, this, &SnapshotReview::toggleDropCurrent);
    connect(save_, &QPushButton::clicked, this, &SnapshotReview::save);
    connect(discard_, &QPushButton::clicked, this, &SnapshotReview::discard);
    clear();
}

SnapshotReview::~SnapshotReview() = default;

void SnapshotReview::clear() {
    snapshots_.clear(), images_.clear(), labels_.clear(), dropped_.clear();
    object_.clear();
    list_->clear();
    canvas_->show({}, {}, {}, false);
    refreshCurrent();
}

bool SnapshotReview::load(const QString& database, const QString& object) {
    try {
        db::ObjectDatabase db(database.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        auto taught = db.taughtObject(object.toStdString());
        if (!taught) {
            message_ = tr("'%1' has no complete teaching session in %2").arg(object, database);
            return false;
        }
        clear();
        database_ = database, object_ = object;
        snapshots_ = std::move(taught->snapshots);
    } catch (const std::exception& e) {
        message_ = QString::fromStdString(e.what());
        return false;
    }
    for (size_t i = 0; i < snapshots_.size(); ++i) {
        const auto& s = snapshots_[i];
        cv::Mat m;
        if (!s.imageJpeg.empty()) m = cv::imdecode(s.imageJpeg, cv::IMREAD_COLOR);
        images_.push_back(m.empty() ? QImage() : toQImage(m));
        list_->addItem(new QListWidgetItem(QString(), list_));
        refreshThumbnail(int(i));
    }
    message_ = tr("reviewing '%1': %2").arg(object, counted(qsizetype(snapshots_.size()), tr("snapshot"), tr("snapshots")));
    if (!snapshots_.empty()) list_->setCurrentRow(0);
    refreshCurrent();
    return true;
}

int SnapshotReview::snapshotCount() const { return int(snapshots_.size()); }
void SnapshotReview::selectSnapshot(int row) { list_->setCurrentRow(row); }
int SnapshotReview::currentSnapshot() const { return list_->currentRow(); }

int SnapshotReview::labelOf(int ordinal) const {
    int row = currentSnapshot();
    if (row < 0 || row >= snapshotCount()) return -1;
    const auto& s = snapshots_[size_t(row)];
    if (auto it = labels_.find(s.id); it != labels_.end())
        if (auto jt = it->second.find(ordinal); jt != it->second.end()) return jt->second;
    return int(s.features.at(size_t(ordinal)).label);
}

bool SnapshotReview::cycleLabelAt(QPointF imagePixel) {
    int row = currentSnapshot();
    if (row < 0 || dropped_.count(snapshots_[size_t(row)].id)) return false;
    int mark = canvas_->markAt(imagePixel, 8);
    if (mark < 0) return false;
    const auto& s = snapshots_[size_t(row)];
    int next = nextLabel(labelOf(mark));
    if (next == int(s.features[size_t(mark)].label) && !s.features[size_t(mark)].operatorSet)
        labels_[s.id].erase(mark);  // back where the stages put it
    else
        labels_[s.id][mark] = next;
    if (labels_[s.id].empty()) labels_.erase(s.id);
    refreshCurrent();
    refreshThumbnail(row);
    return true;
}

void SnapshotReview::toggleDropCurrent() {
    int row = currentSnapshot();
    if (row < 0) return;
    int64_t id = snapshots_[size_t(row)].id;
    if (!dropped_.erase(id)) dropped_.insert(id);
    refreshCurrent();
    refreshThumbnail(row);
}

int SnapshotReview::pendingChanges() const {
    int n = int(dropped_.size());
    for (const auto& [id, m] : labels_) n += dropped_.count(id) ? 0 : int(m.size());
    return n;
}

bool SnapshotReview::save() {
    if (pendingChanges() == 0) {
        message_ = tr("nothing to save");
        return true;
    }
    std::vector<db::SnapshotReview> edits;
    int relabelled = 0;
    for (const auto& [id, m] : labels_) {
        if (dropped_.count(id)) continue;
        db::SnapshotReview e;
        e.snapshotId = id;
        for (const auto& [ordinal, label] : m) e.labels.push_back({ordinal, FeatureLabel(label)}), ++relabelled;
        edits.push_back(std::move(e));
    }
    for (int64_t id : dropped_) edits.push_back({id, {}, true});
    try {
        db::ObjectDatabase db(database_.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        db.applyReview(edits);
    } catch (const std::exception& e) {
        message_ = tr("the review was not saved (nothing changed): %1").arg(QString::fromStdString(e.what()));
        summary_->setText(message_);
        return false;
    }
    QString done = tr("review of '%1' saved: %2 set by hand, %3 dropped")
                       .arg(object_, counted(relabelled, tr("label"), tr("labels")),
                            counted(qsizetype(dropped_.size()), tr("snapshot"), tr("snapshots")));
    load(database_, object_);
    message_ = done;
    summary_->setText(done);
    emit saved(done);
    return true;
}

void SnapshotReview::discard() {
    labels_.clear(), dropped_.clear();
    for (int i = 0; i < snapshotCount(); ++i) refreshThumbnail(i);
    refreshCurrent();
}

void SnapshotReview::refreshThumbnail(int row) {
    const auto& s = snapshots_[size_t(row)];
    int counts[3] = {0, 0, 0};
    for (size_t i = 0; i < s.features.size(); ++i) {
        int l = int(s.features[i].label);
        if (auto it = labels_.find(s.id); it != labels_.end())
            if (auto jt = it->second.find(int(i)); jt != it->second.end()) l = jt->second;
        ++counts[l];
    }
    QListWidgetItem* item = list_->item(row);
    bool dropped = dropped_.count(s.id);
    item->setText(tr("#%1%2\n%3 obj / %4 arm / %5 bg").arg(s.number).arg(dropped ? tr(" (dropped)") : QString())
                      .arg(counts[1]).arg(counts[0]).arg(counts[2]));
    const QImage& img = images_[size_t(row)];
    QPixmap thumb = img.isNull() ? QPixmap(120, 90) : QPixmap::fromImage(img.scaled(120, 90, Qt::KeepAspectRatio, Qt::SmoothTransformation));
    if (img.isNull()) thumb.fill(Qt::darkGray);
    if (dropped) {
        QPainter p(&thumb);
        p.fillRect(thumb.rect(), QColor(0, 0, 0, 160));
    }
    item->setIcon(QIcon(thumb));
}

void SnapshotReview::refreshCurrent() {
    int row = currentSnapshot();
    bool have = row >= 0 && row < snapshotCount();
    drop_->setEnabled(have);
    save_->setEnabled(pendingChanges() > 0);
    discard_->setEnabled(pendingChanges() > 0);
    if (!have) {
        canvas_->show({}, {}, {}, false);
        return;
    }
    const auto& s = snapshots_[size_t(row)];
    std::vector<SnapshotCanvas::Mark> marks;
    for (size_t i = 0; i < s.features.size(); ++i) {
        const auto& f = s.features[i];
        int l = labelOf(int(i));
        bool byHand = l != int(f.label) || f.operatorSet;
        marks.push_back({QPointF(f.feature.left.pt.x, f.feature.left.pt.y), l, byHand,
                         byHand && l != int(f.label) ? tr("%1 (set now; the stages said: %2)")
                                                           .arg(featureLabelName(FeatureLabel(l)))
                                                           .arg(QString::fromStdString(labelReason(f)))
                                                     : QString::fromStdString(labelReason(f))});
    }
    bool dropped = dropped_.count(s.id);
    canvas_->show(images_[size_t(row)], QSize(s.imageSize.width, s.imageSize.height), std::move(marks), dropped);
    drop_->setText(dropped ? tr("Keep snapshot") : tr("Drop snapshot"));
    summary_->setText(tr("'%1', snapshot %2 of %3 (frame %4, t = %5 s): click a feature to change its label "
                         "(object, background, arm); %6 pending")
                          .arg(object_).arg(row + 1).arg(snapshotCount()).arg(s.frame).arg(s.time_s, 0, 'f', 2)
                          .arg(counted(pendingChanges(), tr("change"), tr("changes"))));
}

SnapshotCanvas::SnapshotCanvas(QWidget* parent) : QWidget(parent) {
    setMinimumSize(240, 180);  // the snapshot is fitted to the dock
    setMouseTracking(true);
}

void SnapshotCanvas::show(const QImage& image, QSize imageSize, std::vector<Mark> marks, bool dropped) {
    // Marks are in the snapshot's pixels; a kept image may be smaller (learn-image keeps 512 px).
    image_ = image, imageSize_ = imageSize.isEmpty() ? image.size() : imageSize;
    marks_ = std::move(marks), dropped_ = dropped;
    update();
}

double SnapshotCanvas::scale() const { return ImageFit::of(size(), imageSize_).scale; }
QPointF SnapshotCanvas::fromImage(QPointF image) const { return ImageFit::of(size(), imageSize_).fromImage(image); }
QPointF SnapshotCanvas::toImage(QPointF widget) const { return ImageFit::of(size(), imageSize_).toImage(widget); }

int SnapshotCanvas::markAt(QPointF at, double reach_px) const {
    int best = -1;
    double bestD2 = reach_px * reach_px;
    for (size_t i = 0; i < marks_.size(); ++i) {
        QPointF d = marks_[i].at - at;
        if (double d2 = d.x() * d.x() + d.y() * d.y(); d2 <= bestD2) bestD2 = d2, best = int(i);
    }
    return best;
}

void SnapshotCanvas::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(30, 30, 30));
    if (imageSize_.isEmpty()) {
        p.setPen(Qt::lightGray);
        p.drawText(rect(), Qt::AlignCenter, tr("No snapshot to review"));
        return;
    }
    p.translate(fromImage({0, 0}));
    p.scale(scale(), scale());
    if (!image_.isNull()) p.drawImage(QRectF(QPointF(0, 0), QSizeF(imageSize_)), image_);
    else p.fillRect(QRectF(QPointF(0, 0), QSizeF(imageSize_)), QColor(60, 60, 60));
    p.setRenderHint(QPainter::Antialiasing);
    for (const auto& m : marks_) {
        QPen pen(labelColour(m.label));
        pen.setCosmetic(true);
        pen.setWidthF(m.operatorSet ? 2.5 : 1.5);
        p.setPen(pen);
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(m.at, 4, 4);
        if (m.operatorSet) {
            QPen ring(Qt::white);
            ring.setCosmetic(true);
            p.setPen(ring);
            p.drawEllipse(m.at, 7, 7);
        }
    }
    if (dropped_) {
        p.fillRect(QRectF(QPointF(0, 0), QSizeF(imageSize_)), QColor(0, 0, 0, 150));
        p.setPen(Qt::white);
        QFont f = p.font();
        f.setPointSizeF(24);
        p.setFont(f);
        p.drawText(QRectF(QPointF(0, 0), QSizeF(imageSize_)), Qt::AlignCenter, tr("dropped"));
    }
}

void SnapshotCanvas::mousePressEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton) emit clicked(toImage(e->position()));
}

void SnapshotCanvas::mouseMoveEvent(QMouseEvent* e) {
    int m = markAt(toImage(e->position()), 8);
    if (m < 0) QToolTip::hideText();
    else QToolTip::showText(e->globalPosition().toPoint(), marks_[size_t(m)].why, this);
}

}  // namespace heft::ui
