#pragma once
// Grows an operator's strokes of one class to the object's outline (OpenCV's GrabCut): the
// strokes are certain foreground, a margin around them (a third of their extent + 10 px each
// side) probable foreground, the rest of the image certain background.
#include <opencv2/core/mat.hpp>

namespace heft {

// `mask` holds class values per pixel (CV_8U); returns it with the grown region set to
// `value` (other classes' pixels inside it are overwritten, outside it untouched). An image
// without a stroke of `value` gives the mask back unchanged.
cv::Mat growStrokes(const cv::Mat& image, const cv::Mat& mask, int value, int iterations = 3);

}  // namespace heft
