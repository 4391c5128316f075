#include "ui/object_thumbnail.h"

#include <algorithm>

namespace heft::ui {

QImage objectThumbnail(const QImage& image, const cv::Rect2f& objectBox_px, double scale) {
    if (image.isNull() || objectBox_px.area() <= 0 || scale <= 0) return image;
    constexpr double kMargin = 0.15;  // of the box's larger side, so the object's edge shows
    const double side = std::max(objectBox_px.width, objectBox_px.height) / scale;
    const double margin = kMargin * side + 4;
    QRectF box(objectBox_px.x / scale - margin, objectBox_px.y / scale - margin, objectBox_px.width / scale + 2 * margin,
               objectBox_px.height / scale + 2 * margin);
    QRect crop = box.toAlignedRect().intersected(image.rect());
    return crop.isEmpty() ? image : image.copy(crop);
}

}  // namespace heft::ui
