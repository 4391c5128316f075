#pragma once
// An image fitted into a widget, centred, aspect kept: the mapping between the two; and the zoom
// and pan on top of it that the stereo view and the label canvas share.
#include <QPointF>
#include <QSize>

#include <algorithm>
#include <cmath>

namespace heft::ui {

struct ImageFit {
    double scale = 1;
    QPointF origin;  // widget position of the image's (0, 0)

    static ImageFit of(QSize widget, QSize image) {
        if (image.isEmpty()) return {};
        double s = std::min(widget.width() / double(image.width()), widget.height() / double(image.height()));
        return {s, QPointF((widget.width() - image.width() * s) / 2, (widget.height() - image.height() * s) / 2)};
    }
    QPointF fromImage(QPointF p) const { return origin + p * scale; }
    QPointF toImage(QPointF w) const { return (w - origin) / scale; }
};

// Zoom (1 to 16) about a widget point that stays where it is, and a pan in widget pixels.
struct ZoomPan {
    static constexpr double kMaxZoom = 16;
    double zoom = 1;
    QPointF pan;

    // The content (an image, or the stereo pair side by side) fitted, zoomed about the widget's
    // centre, then panned.
    ImageFit fit(QSize widget, QSize content) const {
        ImageFit f = ImageFit::of(widget, content);
        QPointF centre(widget.width() / 2.0, widget.height() / 2.0);
        f.origin = centre + (f.origin - centre) * zoom + pan;
        f.scale *= zoom;
        return f;
    }
    void zoomAbout(double newZoom, QPointF about, QSize widget, QSize content) {
        QPointF image = fit(widget, content).toImage(about);
        zoom = std::clamp(newZoom, 1.0, kMaxZoom);
        pan = {};
        pan = zoom == 1 ? QPointF() : about - fit(widget, content).fromImage(image);  // the pixel under `about` stays
    }
    // One wheel notch (120 units) zooms by 1.25.
    void wheel(double angleDeltaY, QPointF about, QSize widget, QSize content) {
        zoomAbout(zoom * std::pow(1.25, angleDeltaY / 120.0), about, widget, content);
    }
    void reset() { zoom = 1, pan = {}; }
};

}  // namespace heft::ui
