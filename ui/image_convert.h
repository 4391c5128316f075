#pragma once
// cv::Mat (8-bit grey or BGR) to a QImage that owns its pixels.
#include <QImage>
#include <opencv2/core/mat.hpp>

namespace heft::ui {

QImage toQImage(const cv::Mat& image);
// A QImage to an 8-bit BGR cv::Mat that owns its pixels.
cv::Mat toBgrMat(const QImage& image);

}  // namespace heft::ui
