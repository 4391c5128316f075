#pragma once
// An object's icon in the database list: its snapshot image cut to the box its object features
// cover (with a margin), so that two objects taught in the same scene do not look the same.
#include <QImage>

#include <opencv2/core/types.hpp>

namespace heft::db { class ObjectDatabase; }

namespace heft::ui {

// The crop of `image` (decoded at 1/scale of the snapshot's size) around objectBox_px (full-size
// pixels); the whole image when the box is empty.
QImage objectThumbnail(const QImage& image, const cv::Rect2f& objectBox_px, double scale);

}  // namespace heft::ui
