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

}  // namespace

StereoView::StereoView(QWidget* parent) : QWidget(parent) {
    setMinimumSize(640, 240);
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

QSize StereoView::contentSize() const {
    if (!frame_ || frame_->left.isNull()) return {};
    return QSize(frame_->left.width() * (layout_ == Layout::SideBySide ? 2 : 1), frame_->left.height());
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
    if (!frame_ || frame_->left.isNull() || layout_ == Layout::RightOnly) return std::nullopt;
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
    const double w = frame_->left.width();
    const bool leftShown = layout_ != Layout::RightOnly, rightShown = layout_ != Layout::LeftOnly;
    const double rightAt = layout_ == Layout::SideBySide ? w : 0;  // x of the right image's origin
    const double s = scale();
    p.translate(origin());
    p.scale(s, s);
    if (leftShown) p.drawImage(QPointF(0, 0), frame_->left);
    if (rightShown) p.drawImage(QPointF(rightAt, 0), frame_->right);
    // Aliased cosmetic pens, one state change per colour, primitives in batches: a frame of 2000
    // trails must cost the GUI thread only a few milliseconds (heft_gui_bench).
    auto cosmetic = [](QColor c, double width) {
        QPen pen(c);
        pen.setCosmetic(true);
        pen.setWidthF(width <= 1 ? 0 : width);  // 0: the rasteriser's one-pixel fast path
        return pen;
    };
    if (overlay(Workspace) && leftShown && !frame_->workspaceEdges.isEmpty()) {
        QPen pen = cosmetic(QColor(90, 160, 255), 1);
        pen.setStyle(Qt::DashLine);
        p.setPen(pen);
        p.save();
        p.setClipRect(QRectF(QPointF(0, 0), QSizeF(frame_->left.size())));  // edges leave the image
        p.drawLines(frame_->workspaceEdges);
        p.restore();
    }
    if (showMatches_ && overlay(Features) && layout_ == Layout::SideBySide && !frame_->features.isEmpty()) {
        QVector<QLineF> lines;
        lines.reserve(frame_->features.size());
        for (const auto& f : frame_->features) lines.push_back(QLineF(f.left, f.right + QPointF(w, 0)));
        // Opaque and dim: blending a translucent pen costs 15x as much on the raster engine.
        p.setPen(cosmetic(QColor(40, 110, 60), 1));
        p.drawLines(lines);
    }
    if (overlay(Features) && !frame_->features.isEmpty()) {
        QVector<QRectF> marks;
        marks.reserve(2 * frame_->features.size());
        for (const auto& f : frame_->features) {
            if (leftShown) marks.push_back(QRectF(f.left - QPointF(2.5, 2.5), QSizeF(5, 5)));
            if (rightShown) marks.push_back(QRectF(f.right + QPointF(rightAt - 2.5, -2.5), QSizeF(5, 5)));
        }
        p.setPen(cosmetic(QColor(60, 220, 90), 1));
        p.setBrush(Qt::NoBrush);
        p.drawRects(marks);
    }
    // Teaching: trajectory trails coloured by label (paper 1, Figure 5) and the snapshot's features
    // (left-image positions: drawn where the left image is).
    for (int label = -1; label <= 2 && leftShown; ++label) {
        p.setPen(cosmetic(labelColour(label), 1));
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
    p.setRenderHint(QPainter::Antialiasing);
    // Recognised objects: their inliers and their names at the inliers' centre.
    for (const auto& d : frame_->detections) {
        if (!overlay(Detections) || !leftShown) break;
        QPen in(QColor(255, 60, 200));
        in.setWidthF(2 / s);
        p.setPen(in);
        QPointF centre;
        for (const auto& q : d.inliers_px) p.drawEllipse(q, 4, 4), centre += q;
        if (!d.inliers_px.isEmpty()) centre /= d.inliers_px.size();
        QFont font = p.font();
        font.setPointSizeF(12 / s);
        font.setBold(true);
        p.setFont(font);
        p.drawText(centre + QPointF(8, -8), tr("%1 (%2 inliers) at %3, turned %4° from its view")
                                                .arg(d.object).arg(d.inliers).arg(xyz(d.position_m))
                                                .arg(d.rotation_deg, 0, 'f', 0));
    }
    if (!overlay(Gripper) || !leftShown) return;
    p.setPen(cosmetic(QColor(255, 200, 40), 2));
    p.drawLine(frame_->gripperImage - QPointF(8, 0), frame_->gripperImage + QPointF(8, 0));
    p.drawLine(frame_->gripperImage - QPointF(0, 8), frame_->gripperImage + QPointF(0, 8));
}

}  // namespace heft::ui
