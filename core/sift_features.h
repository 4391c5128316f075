#pragma once
// SIFT keypoints and descriptors of one image (OpenCV's SIFT, descriptors scaled like Lowe's:
// unit vector x 512, so the papers' descriptor distances apply).
#include "core/params.h"

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <vector>

namespace heft {

#define HEFT_SIFT_PARAMS(X)                                                                         \
    X(int, max_features, 0, inRange(0, 1000000), "count", "Keep the strongest N SIFT features per image (0: keep all) [bound: a million features is more than any image at the working size gives]") \
    X(int, octave_layers, 3, inRange(1, 12), "count", "SIFT scale layers per octave (Lowe: 3) [bound: each layer is two more images per octave, 12 about 2.5 GB at the doubled 1600 px base]")                    \
    X(double, contrast_threshold, 0.04, inRange(0, 1), "1", "SIFT contrast threshold (Lowe: 0.04 for 3 layers) [bound: difference-of-Gaussian values lie below 1]")  \
    X(double, edge_threshold, 10.0, aboveUpTo(0, 1000), "1", "SIFT edge (principal curvature ratio) threshold (Lowe: 10) [bound: beyond 1000 every edge is kept anyway]") \
    X(double, sigma, 1.6, inRange(0.5, 8), "px", "SIFT base blur of the first octave (Lowe: 1.6) [bound: below 0.5 the camera's own blur is not undone and OpenCV's kernels vanish; above 8 each kernel outgrows the small octaves]")                  \
    X(bool, parallel_pair, true, noLimit(), "", "Extract the left and right images on two threads")             \
    X(int, max_image_side, 1600, zeroOrInRange(64, 16384), "px",                                                              \
      "Working resolution: an image whose longer side exceeds this is downscaled (area averaging) before SIFT and " \
      "its keypoints mapped back to the original pixels. A 12-50 Mpx photo gives tens of thousands of features, "  \
      "mostly fine texture that a photo from another distance does not repeat, for ten times the time (0: never) [bound: the largest image Heft reads]") \
    X(int, min_image_side, 0, zeroOrInRange(64, 4096), "px",                                                               \
      "An image whose longer side is below this is upsampled (bicubic) before SIFT and its keypoints mapped back: a 200 px "  \
      "shop-site picture gives few features even at SIFT's own doubled first octave (0: never) [bound: the CPU's time]")

struct SiftParams {
    HEFT_SIFT_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "sift.");
    void validate() const;
};

struct ImageFeatures {
    std::vector<cv::KeyPoint> keypoints;  // in the original image's pixels
    cv::Mat descriptors;  // CV_32F, one 128-value row per keypoint
    double pixelScale = 1;  // original pixels per pixel of the working resolution SIFT ran at (>= 1)
};

class SiftExtractor {
public:
    explicit SiftExtractor(SiftParams params = {}) : params_(params) {}
    // Accepts grey or BGR images; throws heft::Error on an empty image. With a region, only that
    // part of the image is searched (no copy: a view), keypoints still in the whole image's pixels;
    // a region too small to hold a SIFT octave gives no features.
    ImageFeatures extract(const cv::Mat& image, const cv::Rect* region = nullptr) const;
    // Both images of a pair; on two threads when params.parallel_pair. Times in milliseconds.
    void extractPair(const cv::Mat& left, const cv::Mat& right, ImageFeatures& outLeft, ImageFeatures& outRight,
                     double* leftMs = nullptr, double* rightMs = nullptr, const cv::Rect* leftRegion = nullptr,
                     const cv::Rect* rightRegion = nullptr) const;
    const SiftParams& params() const { return params_; }

private:
    SiftParams params_;
};

}  // namespace heft
