#include "ui/image_convert.h"

namespace heft::ui {

QImage toQImage(const cv::Mat& m) {
    if (m.empty()) return {};
    if (m.type() == CV_8UC1)
        return QImage(m.data, m.cols, m.rows, int(m.step), QImage::Format_Grayscale8).copy();
    if (m.type() == CV_8UC3)
        return QImage(m.data, m.cols, m.rows, int(m.step), QImage::Format_BGR888).copy();
    return {};
}

cv::Mat toBgrMat(const QImage& image) {
    if (image.isNull()) return {};
    QImage bgr = image.convertToFormat(QImage::Format_BGR888);
    return cv::Mat(bgr.height(), bgr.width(), CV_8UC3, const_cast<uchar*>(bgr.constBits()), size_t(bgr.bytesPerLine())).clone();
}

}  // namespace heft::ui
