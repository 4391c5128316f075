#include "ui/stereo_view.h"

#include "ui/label_colours.h"

#include <QPainter>

namespace heft::ui {

StereoView::StereoView(QWidget* parent) : QWidget(parent) {
    setMinimumSize(640, 240);
    setAutoFillBackground(false);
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

void StereoView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(30, 30, 30));
    if (!frame_ || frame_->left.isNull()) {
        p.setPen(Qt::lightGray);
        p.drawText(rect(), Qt::AlignCenter, tr("No frames yet: press Start"));
        return;
    }
    const QSizeF img = frame_->left.size();
    double scale = std::min(width() / (2 * img.width()), height() / img.height());
    QPointF origin((width() - 2 * img.width() * scale) / 2, (height() - img.height() * scale) / 2);
    p.translate(origin);
    p.scale(scale, scale);
    p.drawImage(QPointF(0, 0), frame_->left);
    p.drawImage(QPointF(img.width(), 0), frame_->right);
    // Aliased cosmetic pens, one state change per colour, primitives in batches: a frame of 2000
    // trails must cost the GUI thread only a few milliseconds (heft_gui_bench).
    auto cosmetic = [](QColor c, double width) {
        QPen pen(c);
        pen.setCosmetic(true);
        pen.setWidthF(width <= 1 ? 0 : width);  // 0: the rasteriser's one-pixel fast path
        return pen;
    };
    if (showMatches_ && overlay(Features) && !frame_->features.isEmpty()) {
        QVector<QLineF> lines;
        lines.reserve(frame_->features.size());
        for (const auto& f : frame_->features) lines.push_back(QLineF(f.left, f.right + QPointF(img.width(), 0)));
        // Opaque and dim: blending a translucent pen costs 15x as much on the raster engine.
        p.setPen(cosmetic(QColor(40, 110, 60), 1));
        p.drawLines(lines);
    }
    if (overlay(Features) && !frame_->features.isEmpty()) {
        QVector<QRectF> marks;
        marks.reserve(2 * frame_->features.size());
        for (const auto& f : frame_->features) {
            marks.push_back(QRectF(f.left - QPointF(2.5, 2.5), QSizeF(5, 5)));
            marks.push_back(QRectF(f.right + QPointF(img.width() - 2.5, -2.5), QSizeF(5, 5)));
        }
        p.setPen(cosmetic(QColor(60, 220, 90), 1));
        p.setBrush(Qt::NoBrush);
        p.drawRects(marks);
    }
    // Teaching: trajectory trails coloured by label (paper 1, Figure 5) and the snapshot's features.
    for (int label = -1; label <= 2; ++label) {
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
        if (!overlay(Detections)) break;
        QPen in(QColor(255, 60, 200));
        in.setWidthF(2 / scale);
        p.setPen(in);
        QPointF centre;
        for (const auto& q : d.inliers_px) p.drawEllipse(q, 4, 4), centre += q;
        if (!d.inliers_px.isEmpty()) centre /= d.inliers_px.size();
        QFont font = p.font();
        font.setPointSizeF(12 / scale);
        font.setBold(true);
        p.setFont(font);
        p.drawText(centre + QPointF(8, -8), tr("%1 (%2 inliers, %3 m)").arg(d.object).arg(d.inliers).arg(d.position_m.z(), 0, 'f', 2));
    }
    if (!overlay(Gripper)) return;
    p.setPen(cosmetic(QColor(255, 200, 40), 2));
    p.drawLine(frame_->gripperImage - QPointF(8, 0), frame_->gripperImage + QPointF(8, 0));
    p.drawLine(frame_->gripperImage - QPointF(0, 8), frame_->gripperImage + QPointF(0, 8));
}

}  // namespace heft::ui
