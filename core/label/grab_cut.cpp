#include "core/label/grab_cut.h"

#include "core/error.h"

#include <opencv2/imgproc.hpp>

namespace heft {

cv::Mat growStrokes(const cv::Mat& image, const cv::Mat& mask, int value, int iterations) {
    if (image.empty() || image.type() != CV_8UC3 || mask.type() != CV_8U || mask.size() != image.size())
        throw Error("grab-cut needs a colour image and a label mask of its size");
    cv::Mat strokes = mask == value;
    cv::Rect box = cv::boundingRect(strokes);
    if (box.area() == 0) return mask.clone();
    int mx = box.width / 3 + 10, my = box.height / 3 + 10;
    box = cv::Rect(box.x - mx, box.y - my, box.width + 2 * mx, box.height + 2 * my) & cv::Rect(0, 0, mask.cols, mask.rows);
    cv::Mat gc(mask.size(), CV_8U, cv::Scalar(cv::GC_BGD));
    gc(box).setTo(cv::GC_PR_FGD);
    gc.setTo(cv::GC_FGD, strokes);
    cv::Mat bgModel, fgModel;
    cv::grabCut(image, gc, box, bgModel, fgModel, iterations, cv::GC_INIT_WITH_MASK);
    cv::Mat result = mask.clone();
    result.setTo(value, (gc == cv::GC_FGD) | (gc == cv::GC_PR_FGD));
    return result;
}

}  // namespace heft
