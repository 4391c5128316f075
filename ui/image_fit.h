#pragma once
// An image fitted into a widget, centred, aspect kept: the mapping between the two.
#include <QPointF>
#include <QSize>

#include <algorithm>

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

}  // namespace heft::ui
