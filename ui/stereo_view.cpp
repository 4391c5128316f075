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
    p.setRenderHint(QPainter::Antialiasing);
    QPen pen(QColor(60, 220, 90));
    pen.setWidthF(1.2 / scale);
    // Teaching: trajectory trails coloured by label (paper 1, Figure 5) and the snapshot's features.
    for (const auto& t : frame_->tracks) {
        QPen trail(labelColour(t.label));
        trail.setWidthF(1.5 / scale);
        p.setPen(trail);
        if (t.trail.size() > 1) p.drawPolyline(t.trail.data(), int(t.trail.size()));
        p.drawEllipse(t.head, 2, 2);
    }
    for (const auto& f : frame_->snapshot) {
        QPen mark(labelColour(f.label));
        mark.setWidthF(2 / scale);
        p.setPen(mark);
        p.drawRect(QRectF(f.at - QPointF(5, 5), QSizeF(10, 10)));
    }
    for (const auto& f : frame_->features) {
        p.setPen(pen);
        p.drawEllipse(f.left, 3, 3);
        p.drawEllipse(f.right + QPointF(img.width(), 0), 3, 3);
        if (showMatches_) {
            QPen thin(QColor(60, 220, 90, 70));
            thin.setWidthF(0.8 / scale);
            p.setPen(thin);
            p.drawLine(f.left, f.right + QPointF(img.width(), 0));
        }
    }
    // Recognised objects: their inliers and their names at the inliers' centre.
    for (const auto& d : frame_->detections) {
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
    QPen gripper(QColor(255, 200, 40));
    gripper.setWidthF(2 / scale);
    p.setPen(gripper);
    p.drawLine(frame_->gripperImage - QPointF(8, 0), frame_->gripperImage + QPointF(8, 0));
    p.drawLine(frame_->gripperImage - QPointF(0, 8), frame_->gripperImage + QPointF(0, 8));
}

}  // namespace heft::ui
