#include "ui/stereo_view.h"

#include "ui/label_colours.h"

#include <QElapsedTimer>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace heft::ui {

namespace {

const QColor kDetectionColour(255, 60, 200);
const QColor kSiftRegionColour(200, 200, 200);  // the part of the image SIFT searched

const char* labelText(int label) {
    switch (label) {
        case 0: return "arm";
        case 1: return "object";
        case 2: return "background";
        default: return "not snapshotted yet";
    }
}

// The element of `items` whose `at` member lies nearest `to`, within `reach` (null: none).
template <class T>
const T* nearest(const QVector<T>& items, QPointF T::*at, QPointF to, double reach) {
    const T* best = nullptr;
    double bestD2 = reach * reach;
    for (const auto& item : items) {
        QPointF d = item.*at - to;
        if (double d2 = d.x() * d.x() + d.y() * d.y(); d2 < bestD2) bestD2 = d2, best = &item;
    }
    return best;
}

QString xyz(const QVector3D& p) {
    return QString("(%1, %2, %3) m").arg(p.x(), 0, 'f', 3).arg(p.y(), 0, 'f', 3).arg(p.z(), 0, 'f', 3);
}

// Aliased cosmetic pens, one state change per colour, primitives in batches: a frame of 2000
// trails must cost the GUI thread only a few milliseconds (heft_gui_bench).
QPen cosmeticPen(QColor c, double width) {
    QPen pen(c);
    pen.setCosmetic(true);
    pen.setWidthF(width <= 1 ? 0 : width);  // 0: the rasteriser's one-pixel fast path
    return pen;
}

}  // namespace

StereoView::StereoView(QWidget* parent) : QWidget(parent) {
    setMinimumSize(280, 180);  // the images are fitted to what the window leaves
    setAutoFillBackground(false);
    setMouseTracking(true);  // hover descriptions
}

void StereoView::showFrame(LiveFramePtr frame) {
    frame_ = std::move(frame);
    update();
}

void StereoView::setOverlay(Overlay o, bool on) {
    overlays_ = on ? overlays_ | o : overlays_ & ~o;
    update();
}

void StereoView::setShowMatches(bool on) {
    showMatches_ = on;
    update();
}

void StereoView::setLayout(Layout l) {
    layout_ = l;
    resetZoom();
}

StereoView::Layout StereoView::shownLayout() const {
    if (layout_ != Layout::Auto) return layout_;
    if (!frame_ || frame_->left.isNull()) return Layout::SideBySide;
    const QSize one = frame_->left.size();
    const double single = ImageFit::of(size(), one).scale, pair = ImageFit::of(size(), QSize(2 * one.width(), one.height())).scale;
    return pair >= kPairShare * single ? Layout::SideBySide : Layout::LeftOnly;
}

QSize StereoView::contentSize() const {
    if (!frame_ || frame_->left.isNull()) return {};
    return QSize(frame_->left.width() * (shownLayout() == Layout::SideBySide ? 2 : 1), frame_->left.height());
}

double StereoView::scale() const { return frame_ && !frame_->left.isNull() ? zoom_.fit(size(), contentSize()).scale : 1; }

QPointF StereoView::origin() const { return frame_ && !frame_->left.isNull() ? zoom_.fit(size(), contentSize()).origin : QPointF(); }

void StereoView::setZoom(double zoom, QPointF about) {
    zoom_.zoomAbout(zoom, about, size(), contentSize());
    update();
}

void StereoView::resetZoom() {
    zoom_.reset();
    update();
}

std::optional<QPointF> StereoView::toLeftImage(QPointF widget) const {
    if (!frame_ || frame_->left.isNull() || shownLayout() == Layout::RightOnly) return std::nullopt;
    QPointF p = (widget - origin()) / scale();
    if (p.x() < 0 || p.y() < 0 || p.x() >= frame_->left.width() || p.y() >= frame_->left.height()) return std::nullopt;
    return p;
}

QPointF StereoView::fromLeftImage(QPointF image) const { return origin() + image * scale(); }

QString StereoView::describeAt(QPointF widget) const {
    auto at = toLeftImage(widget);
    if (!at) return {};
    double reach = 6 / scale();
    if (const LiveTrack* track = nearest(frame_->tracks, &LiveTrack::head, *at, reach))
        return tr("trajectory %1: %2 features long\n3D %3 (left camera)\nlabel: %4")
            .arg(track->id).arg(track->length).arg(xyz(track->head_m))
            .arg(track->why.isEmpty() ? QString(labelText(track->label)) : track->why);
    if (const LiveFeature* feature = nearest(frame_->features, &LiveFeature::left, *at, reach))
        return tr("stereo feature at (%1, %2) px, disparity %3 px\n3D %4 (left camera)")
            .arg(feature->left.x(), 0, 'f', 1).arg(feature->left.y(), 0, 'f', 1)
            .arg(feature->left.x() - feature->right.x(), 0, 'f', 1).arg(xyz(feature->position_m));
    return {};
}

void StereoView::wheelEvent(QWheelEvent* e) {
    zoom_.wheel(e->angleDelta().y(), e->position(), size(), contentSize());
    update();
    e->accept();
}

void StereoView::mousePressEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton && zoom_.zoom > 1) dragFrom_ = e->position();
}

void StereoView::mouseMoveEvent(QMouseEvent* e) {
    if (dragFrom_) {
        zoom_.pan += e->position() - *dragFrom_;
        dragFrom_ = e->position();
        update();
        return;
    }
    QString text = describeAt(e->position());
    if (text.isEmpty()) QToolTip::hideText();
    else QToolTip::showText(e->globalPosition().toPoint(), text, this);
}

void StereoView::mouseReleaseEvent(QMouseEvent*) { dragFrom_.reset(); }

void StereoView::mouseDoubleClickEvent(QMouseEvent*) { resetZoom(); }

void StereoView::paintEvent(QPaintEvent*) {
    QElapsedTimer clock;
    clock.start();
    struct Timed {
        QElapsedTimer& c;
        double& ms;
        ~Timed() { ms = c.nsecsElapsed() / 1e6; }
    } timed{clock, paintMs_};
    QPainter p(this);
    p.fillRect(rect(), QColor(30, 30, 30));
    if (!frame_ || frame_->left.isNull()) {
        p.setPen(Qt::lightGray);
        p.drawText(rect(), Qt::AlignCenter, tr("No frames yet: press Start"));
        return;
    }
    const Layout layout = shownLayout();
    Shown shown;
    shown.left = layout != Layout::RightOnly, shown.right = layout != Layout::LeftOnly;
    shown.sideBySide = layout == Layout::SideBySide;
    shown.rightAt = shown.sideBySide ? frame_->left.width() : 0;
    const double s = scale();
    p.translate(origin());
    p.scale(s, s);
    if (shown.left) p.drawImage(QPointF(0, 0), frame_->left);
    if (shown.right) p.drawImage(QPointF(shown.rightAt, 0), frame_->right);
    paintRegions(p, shown);
    paintFeatures(p, shown);
    if (shown.left) paintTrails(p);
    p.setRenderHint(QPainter::Antialiasing);
    if (shown.left) paintInliersAndGripper(p);
    // Text in widget pixels: readable at any zoom, kept inside the view.
    p.resetTransform();
    if (overlay(Detections) && shown.left) paintDetectionLabels(p);
    paintLegend(p, int(frame_->features.size()));
}

// The workspace's edges and where SIFT looked this frame (teaching detects around the gripper
// only, region.mode).
void StereoView::paintRegions(QPainter& p, const Shown& shown) const {
    if (overlay(Workspace) && shown.left && !frame_->workspaceEdges.isEmpty()) {
        QPen pen = cosmeticPen(QColor(90, 160, 255), 1);
        pen.setStyle(Qt::DashLine);
        p.setPen(pen);
        p.save();
        p.setClipRect(QRectF(QPointF(0, 0), QSizeF(frame_->left.size())));  // edges leave the image
        p.drawLines(frame_->workspaceEdges);
        p.restore();
    }
    if (overlay(Workspace) && !frame_->siftRegionLeft.isNull()) {
        QPen pen = cosmeticPen(kSiftRegionColour, 1);
        pen.setStyle(Qt::DotLine);
        p.setPen(pen);
        p.setBrush(Qt::NoBrush);
        if (shown.left) p.drawRect(frame_->siftRegionLeft);
        if (shown.right) p.drawRect(frame_->siftRegionRight.translated(int(shown.rightAt), 0));
    }
}

// The stereo features in both images, and (side by side) a sample of their correspondences.
void StereoView::paintFeatures(QPainter& p, const Shown& shown) {
    matchesDrawn_ = 0;
    if (showMatches_ && overlay(Features) && shown.sideBySide && !frame_->features.isEmpty()) {
        QVector<QLineF> lines;
        const qsizetype n = frame_->features.size();
        const double step = std::max(1.0, double(n) / kMaxCorrespondences);  // evenly over the list
        for (double k = 0; k < double(n) && lines.size() < kMaxCorrespondences; k += step) {
            const auto& f = frame_->features[qsizetype(k)];
            lines.push_back(QLineF(f.left, f.right + QPointF(shown.rightAt, 0)));
        }
        matchesDrawn_ = int(lines.size());
        // Opaque and dim: blending a translucent pen costs 15x as much on the raster engine.
        p.setPen(cosmeticPen(QColor(40, 110, 60), 1));
        p.drawLines(lines);
    }
    if (overlay(Features) && !frame_->features.isEmpty()) {
        QVector<QRectF> marks;
        marks.reserve(2 * frame_->features.size());
        for (const auto& f : frame_->features) {
            if (shown.left) marks.push_back(QRectF(f.left - QPointF(2.5, 2.5), QSizeF(5, 5)));
            if (shown.right) marks.push_back(QRectF(f.right + QPointF(shown.rightAt - 2.5, -2.5), QSizeF(5, 5)));
        }
        p.setPen(cosmeticPen(QColor(60, 220, 90), 1));
        p.setBrush(Qt::NoBrush);
        p.drawRects(marks);
    }
}

// Teaching: trajectory trails coloured by label (paper 1, Figure 5) and the snapshot's features
// (left-image positions: drawn where the left image is).
void StereoView::paintTrails(QPainter& p) const {
    for (int label = -1; label <= 2; ++label) {
        p.setPen(cosmeticPen(labelColour(label), 1));
        QVector<QRectF> heads;
        QVector<QLineF> segments;
        for (const auto& t : frame_->tracks) {
            if (t.label != label || !overlay(Trails)) continue;
            for (qsizetype k = 1; k < t.trail.size(); ++k) segments.push_back(QLineF(t.trail[k - 1], t.trail[k]));
            heads.push_back(QRectF(t.head - QPointF(1.5, 1.5), QSizeF(3, 3)));
        }
        p.drawLines(segments);
        p.drawRects(heads);
        QVector<QRectF> marks;
        for (const auto& f : frame_->snapshot)
            if (f.label == label && overlay(Snapshots)) marks.push_back(QRectF(f.at - QPointF(5, 5), QSizeF(10, 10)));
        p.drawRects(marks);
    }
}

// Recognised objects' inliers (their names are drawn over everything, after) and the gripper.
void StereoView::paintInliersAndGripper(QPainter& p) const {
    for (const auto& d : frame_->detections) {
        if (!overlay(Detections)) break;
        QPen in(kDetectionColour);
        in.setWidthF(2 / scale());
        p.setPen(in);
        for (const auto& q : d.inliers_px) p.drawEllipse(q, 4, 4);
    }
    if (overlay(Gripper)) {
        p.setPen(cosmeticPen(QColor(255, 200, 40), 2));
        p.drawLine(frame_->gripperImage - QPointF(8, 0), frame_->gripperImage + QPointF(8, 0));
        p.drawLine(frame_->gripperImage - QPointF(0, 8), frame_->gripperImage + QPointF(0, 8));
    }
}

// Each detection's name and pose on a dark box near its inliers' centre, inside the view.
void StereoView::paintDetectionLabels(QPainter& p) const {
    QFont font = p.font();
    font.setPointSizeF(10);
    p.setFont(font);
    const QFontMetrics metrics(font);
    for (const auto& d : frame_->detections) {
        QPointF centre;
        for (const auto& q : d.inliers_px) centre += q;
        if (!d.inliers_px.isEmpty()) centre /= d.inliers_px.size();
        QString text = tr("%1: %2 inliers\n%3, turned %4°").arg(d.object).arg(d.inliers).arg(xyz(d.position_m))
                           .arg(d.rotation_deg, 0, 'f', 0);
        if (d.inBase) text += tr("\narm base %1").arg(xyz(d.positionBase_m));
        if (d.objectPose) text += tr("\nheld at %1, yaw %2°").arg(xyz(d.objectOriginBase_m)).arg(d.objectYawBase_deg, 0, 'f', 0);
        QRect box = metrics.boundingRect(QRect(0, 0, 1000, 200), Qt::AlignLeft, text).adjusted(-5, -3, 5, 3);
        box.moveTopLeft((fromLeftImage(centre) + QPointF(10, -box.height() - 6)).toPoint());
        // Inside the widget: shifted back from whichever edge it crosses.
        box.moveLeft(std::clamp(box.left(), 2, std::max(2, width() - box.width() - 2)));
        box.moveTop(std::clamp(box.top(), 2, std::max(2, height() - box.height() - 2)));
        p.setPen(kDetectionColour);
        p.setBrush(QColor(0, 0, 0, 190));
        p.drawRoundedRect(box, 3, 3);
        p.setPen(Qt::white);
        p.drawText(box.adjusted(5, 3, -5, -3), Qt::AlignLeft, text);
    }
}

// What the colours mean, in the bottom-left corner: the labels of trails and snapshot features
// while teaching, the stereo features and detections otherwise.
void StereoView::paintLegend(QPainter& p, int correspondences) const {
    QVector<std::pair<QColor, QString>> entries;
    if (!frame_->tracks.isEmpty() && overlay(Trails)) {
        for (int label : {1, 0, 2, -1}) entries.push_back({labelColour(label), tr(labelText(label))});
    } else if (overlay(Features) && !frame_->features.isEmpty()) {
        entries.push_back({QColor(60, 220, 90), tr("stereo feature")});
    }
    if (matchesDrawn_ > 0) entries.push_back({QColor(40, 110, 60), tr("%1 of %2 correspondences").arg(matchesDrawn_).arg(correspondences)});
    if (overlay(Detections) && !frame_->detections.isEmpty()) entries.push_back({kDetectionColour, tr("detection inlier")});
    if (overlay(Gripper) && !frame_->tracks.isEmpty()) entries.push_back({QColor(255, 200, 40), tr("gripper")});
    if (overlay(Workspace) && !frame_->siftRegionLeft.isNull()) entries.push_back({kSiftRegionColour, tr("SIFT region")});
    if (entries.isEmpty()) return;
    QFont font = p.font();
    font.setPointSizeF(9);
    p.setFont(font);
    const QFontMetrics metrics(font);
    const int line = metrics.height() + 2, swatch = metrics.height() - 4;
    int textWidth = 0;
    for (const auto& e : entries) textWidth = std::max(textWidth, metrics.horizontalAdvance(e.second));
    QRect box(6, height() - 6 - int(entries.size()) * line - 8, textWidth + swatch + 20, int(entries.size()) * line + 8);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 170));
    p.drawRoundedRect(box, 3, 3);
    for (qsizetype k = 0; k < entries.size(); ++k) {
        const int y = box.top() + 4 + int(k) * line;
        p.fillRect(QRect(box.left() + 6, y + 3, swatch, swatch), entries[k].first);
        p.setPen(Qt::white);
        p.drawText(QPoint(box.left() + 12 + swatch, y + metrics.ascent() + 1), entries[k].second);
    }
}

}  // namespace heft::ui
