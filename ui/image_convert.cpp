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

}  // namespace heft::ui
