#include "ui/label_canvas.h"

#include "ui/image_fit.h"

#include <QKeyEvent>
#include <QWheelEvent>
#include <QMouseEvent>
#include <QPainter>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace heft::ui {

QColor classColour(int value) {
    if (value == 0) return {110, 140, 255};
    if (value == 1) return {255, 150, 40};
    static const QColor objects[] = {{60, 220, 90}, {230, 60, 200}, {240, 230, 60}, {60, 220, 230}, {250, 90, 90}};
    return objects[(value - 2) % 5];
}

LabelCanvas::LabelCanvas(QWidget* parent) : QWidget(parent) {
    setMinimumSize(240, 180);  // the image is fitted to whatever size the dock gives
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
}

void LabelCanvas::setImage(const QImage& image, const std::vector<cv::Point2f>& features) {
    image_ = image, features_ = features, polygon_.clear();
    update();
}

void LabelCanvas::setMask(const cv::Mat& mask) {
    mask_ = mask.clone();
    refreshOverlay();
}

void LabelCanvas::setTool(Tool t) {
    tool_ = t;
    polygon_.clear();
    update();
}

void LabelCanvas::refreshOverlay() {
    overlay_ = QImage(mask_.cols, mask_.rows, QImage::Format_ARGB32);
    for (int y = 0; y < mask_.rows; ++y) {
        auto* line = reinterpret_cast<QRgb*>(overlay_.scanLine(y));
        const uint8_t* m = mask_.ptr<uint8_t>(y);
        for (int x = 0; x < mask_.cols; ++x) {
            QColor c = classColour(m[x]);
            line[x] = m[x] == 0 ? qRgba(0, 0, 0, 0) : qRgba(c.red(), c.green(), c.blue(), 90);
        }
    }
    update();
}

double LabelCanvas::scale() const { return zoom_.fit(size(), image_.size()).scale; }
QPointF LabelCanvas::fromImage(QPointF image) const { return zoom_.fit(size(), image_.size()).fromImage(image); }
QPointF LabelCanvas::toImage(QPointF widget) const { return zoom_.fit(size(), image_.size()).toImage(widget); }

void LabelCanvas::setZoom(double zoom, QPointF about) {
    zoom_.zoomAbout(zoom, about, size(), image_.size());
    update();
}

bool LabelCanvas::event(QEvent* e) {
    // The canvas's own keys win over the window's shortcuts while it has the focus.
    if (e->type() == QEvent::ShortcutOverride) {
        int key = static_cast<QKeyEvent*>(e)->key();
        if (key == Qt::Key_0 || key == Qt::Key_Return || key == Qt::Key_Enter || key == Qt::Key_Escape) {
            e->accept();
            return true;
        }
    }
    return QWidget::event(e);
}

void LabelCanvas::wheelEvent(QWheelEvent* e) {
    zoom_.wheel(e->angleDelta().y(), e->position(), size(), image_.size());
    update();
    e->accept();
}

void LabelCanvas::closePolygon() {
    if (polygon_.size() >= 3 && !mask_.empty()) {
        cv::Mat before = mask_.clone();
        std::vector<cv::Point> pts;
        for (auto p : polygon_) pts.push_back(cv::Point(int(std::lround(p.x())), int(std::lround(p.y()))));
        cv::fillPoly(mask_, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(class_));
        refreshOverlay();
        emit edited(before, mask_.clone());
    }
    polygon_.clear();
    update();
}

void LabelCanvas::mousePressEvent(QMouseEvent* e) {
    if (e->button() == Qt::RightButton) {
        panFrom_ = e->position();
        return;
    }
    if (mask_.empty() || e->button() != Qt::LeftButton) return;
    QPointF at = toImage(e->position());
    if (tool_ == Tool::Polygon) {
        polygon_.push_back(at);
        update();
    } else if (tool_ == Tool::Brush) {
        strokeStart_ = mask_.clone();
        painting_ = true;
        cv::circle(mask_, cv::Point(int(at.x()), int(at.y())), brush_, cv::Scalar(class_), cv::FILLED);
        refreshOverlay();
    } else {
        // The nearest feature within 6 screen pixels: its pixel (and a little disc) takes the class.
        double reach = 6 / scale(), best = reach * reach;
        int hit = -1;
        for (size_t i = 0; i < features_.size(); ++i) {
            double dx = features_[i].x - at.x(), dy = features_[i].y - at.y();
            if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, hit = int(i);
        }
        if (hit < 0) return;
        cv::Point p(std::clamp(int(std::lround(features_[size_t(hit)].x)), 0, mask_.cols - 1),
                    std::clamp(int(std::lround(features_[size_t(hit)].y)), 0, mask_.rows - 1));
        cv::Mat before = mask_.clone();
        int value = mask_.at<uint8_t>(p) == class_ ? 0 : class_;
        cv::circle(mask_, p, 2, cv::Scalar(value), cv::FILLED);
        refreshOverlay();
        emit edited(before, mask_.clone());
    }
}

void LabelCanvas::mouseMoveEvent(QMouseEvent* e) {
    if (panFrom_) {
        zoom_.pan += e->position() - *panFrom_;
        panFrom_ = e->position();
        update();
        return;
    }
    if (!painting_) return;
    QPointF at = toImage(e->position());
    cv::circle(mask_, cv::Point(int(at.x()), int(at.y())), brush_, cv::Scalar(class_), cv::FILLED);
    refreshOverlay();
}

void LabelCanvas::mouseReleaseEvent(QMouseEvent*) {
    panFrom_.reset();
    if (!painting_) return;
    painting_ = false;
    emit edited(strokeStart_, mask_.clone());
}

void LabelCanvas::mouseDoubleClickEvent(QMouseEvent* e) {
    if (tool_ != Tool::Polygon) return;
    // The press of the double click added a vertex already; it closes the polygon there.
    closePolygon();
}

void LabelCanvas::keyPressEvent(QKeyEvent* e) {
    if (tool_ == Tool::Polygon && (e->key() == Qt::Key_Return || e->key() == Qt::Key_Enter)) closePolygon();
    else if (e->key() == Qt::Key_Escape) polygon_.clear(), update();
    else if (e->key() == Qt::Key_0) setZoom(1, {});
    else QWidget::keyPressEvent(e);
}

void LabelCanvas::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(30, 30, 30));
    if (image_.isNull()) {
        p.setPen(Qt::lightGray);
        p.drawText(rect(), Qt::AlignCenter, tr("Open a test set and pick an image"));
        return;
    }
    p.translate(fromImage({0, 0}));
    p.scale(scale(), scale());
    p.drawImage(QPointF(0, 0), image_);
    if (!overlay_.isNull()) p.drawImage(QPointF(0, 0), overlay_);
    std::map<int, QVector<QRectF>> marksOf;  // by the class under each feature
    for (const auto& f : features_) {
        if (mask_.empty()) break;
        cv::Point q(std::clamp(int(std::lround(f.x)), 0, mask_.cols - 1), std::clamp(int(std::lround(f.y)), 0, mask_.rows - 1));
        marksOf[mask_.at<uint8_t>(q)].push_back(QRectF(f.x - 2, f.y - 2, 4, 4));
    }
    for (const auto& [cls, marks] : marksOf) {
        QPen pen(classColour(cls));
        pen.setCosmetic(true);
        p.setPen(pen);
        p.drawRects(marks);
    }
    if (!polygon_.empty()) {
        QPen pen(Qt::white);
        pen.setCosmetic(true);
        pen.setWidthF(1.5);
        p.setPen(pen);
        QPolygonF poly;
        for (auto q : polygon_) poly << q;
        p.drawPolyline(poly);
    }
}

}  // namespace heft::ui
