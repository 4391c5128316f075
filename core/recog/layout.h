#pragma once
// A flat object's global layout, for what local features cannot find: a plain canvas or a dark
// sheet under glass has too few SIFT features whose descriptors survive the ratio test, yet its
// picture as a whole (where it is lighter and darker) is its own. The scene's candidate regions
// are the image's convex quadrilaterals (frames, panels, posters), each rectified and compared
// with the learned images' layouts.
//
// Acceptance is a contrario, like the other paths (verification.h, rigid_chance.h): the chance
// that a region as close as this to a learned layout is an unrelated picture is the fraction of
// pairs of different learned objects whose layouts are at least as close (the references are
// unrelated to each other by construction), and
//     NFA = references * regions * that fraction   (at least one pair's worth),
// accepted at 10^recog.max_log_nfa. One pair's worth is the least the fraction can be, so the NFA
// is at least 2 * regions / (references - 1): a database of few references knows too little of
// chance to accept a region of a photo with many (ten references, five regions: NFA >= 1.1).
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <cstdint>
#include <vector>

namespace heft {

// 16 x 16 cells of the picture's inner 80% (frames and borders differ between a reference and a
// photo), grey, zero mean and unit deviation: light changes neither. Row vector of 256 CV_32F;
// empty for a picture without any variation.
constexpr int kLayoutSide = 16;
cv::Mat layoutOf(const cv::Mat& picture);
// 1 - the correlation of two layouts: 0 the same, 1 unrelated, 2 inverted.
double layoutDistance(const cv::Mat& a, const cv::Mat& b);

struct QuadParams {
    double minAreaFraction = 0.02;  // of the image
    double maxCornerDeviation_deg = 25;  // from a right angle: a picture seen within about 40 deg of frontal
};

// The image's convex quadrilaterals (original pixels; corners top-left, top-right, bottom-right,
// bottom-left), found at a 512 px working size by edges at three thresholds; near-duplicates
// (intersection over union above 0.9) once.
std::vector<std::vector<cv::Point2f>> quadProposals(const cv::Mat& image, const QuadParams& params);

// A scene region as the recognizer compares it: its outline, layout and width over height.
struct LayoutRegion {
    std::vector<cv::Point2f> outline;
    cv::Mat layout;
    double aspect = 1;
};
// The image-learned views' layouts (rows of a CV_32F matrix), their objects, views and width over
// height, and the distances between the layouts of different objects (sorted): what unrelated
// pictures give. The recognizer learns them once and keeps them in its feature store.
struct LearnedLayouts {
    cv::Mat layouts;
    std::vector<int> object;
    std::vector<int64_t> view;
    std::vector<double> aspect;
    std::vector<float> unrelatedDistances;
};

// quadProposals' regions of an image with their layouts (flat ones left out).
std::vector<LayoutRegion> layoutRegions(const cv::Mat& image, const QuadParams& params);

}  // namespace heft
