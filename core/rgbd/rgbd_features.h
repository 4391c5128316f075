#pragma once
// The local features of paper 2 on a masked high-resolution image: Gray-SIFT with the keypoints
// oriented either by SIFT's dominant local gradient (Local) or along the direction away from the
// object's centre (Radial, the paper's scheme: rotation invariant, yet it keeps the object's
// shape), and CyColor, a local colour feature from the hue and saturation of HSV at the same
// keypoints, in the same orientation.
#include "core/params.h"

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

namespace heft {

#define HEFT_RGBD_FEATURE_PARAMS(X)                                                                              \
    X(std::string, orientation, "radial", oneOf("radial|local"), "", "Keypoint orientation: radial (paper 2) or local (SIFT's dominant gradient)") \
    X(double, contrast_threshold, 0.03, inRange(0, 1), "", "SIFT contrast threshold on the masked grey image [bound: difference-of-Gaussian values lie below 1]")                 \
    X(int, max_keypoints, 1500, inRange(10, 1000000), "count", "Strongest keypoints kept per object view [bound: more than any view gives]")                           \
    X(int, mask_erode_px, 6, inRange(0, 1000), "px", "Keypoints are detected this far inside the mask (its filled border holds table) [bound: more than any mask is wide]") \
    X(double, cycolor_radius, 1.5, aboveUpTo(0, 100), "x keypoint size", "CyColor: the patch's half side, in keypoint sizes [bound: larger than any view]")     \
    X(double, cycolor_grey_saturation, 0.15, inRange(0, 1), "0..1", "CyColor: pixels less saturated than this count as grey") \
    X(int, vocabulary_gray, 200, inRange(2, 10000), "words", "Bag of Words: Gray-SIFT vocabulary size (k-means) [bound: k-means time grows with words x descriptors]")                 \
    X(int, vocabulary_color, 100, inRange(2, 10000), "words", "Bag of Words: CyColor vocabulary size (k-means) [bound: k-means time grows with words x descriptors]")                  \
    X(double, fused_weight_gray, 0.5, inRange(0, 1), "0..1", "Fused: weight of the Gray-SIFT similarity (CyColor: the rest)") \
    X(int, kmeans_seed, 2014, noLimit(), "", "Bag of Words: k-means seed (the vocabulary is deterministic)")

struct RgbdFeatureParams {
    HEFT_RGBD_FEATURE_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "rgbd.");
    void validate() const;  // throws heft::Error
    bool radial() const { return orientation == "radial"; }
};

constexpr int kCyColorSize = 32;  // 2x2 cells x (6 hue bins + 2 grey levels)

struct ObjectView {
    std::vector<cv::KeyPoint> keypoints;  // image coordinates
    cv::Mat gray;   // CV_32F x 128: Gray-SIFT, one row per keypoint
    cv::Mat color;  // CV_32F x kCyColorSize: CyColor
    cv::Point2f centre;  // of the mask (the Radial scheme's origin)
    double ms = 0;
};

// Throws heft::Error when the mask is empty or not the image's size. `at`: describe these
// keypoints (image coordinates, their size) instead of detecting SIFT's; Local then gives each the
// dominant gradient direction of its neighbourhood, as SIFT's detector would.
// `centre`: the Radial scheme's origin in image coordinates (objectCentreInImage); without it the
// mask's centroid.
ObjectView extractObjectView(const cv::Mat& bgr, const cv::Mat& mask, const RgbdFeatureParams& params,
                             const std::vector<cv::KeyPoint>* at = nullptr, const cv::Point2f* centre = nullptr);

}  // namespace heft
