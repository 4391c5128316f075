#pragma once
// What makes a set of matches a detection one can act on (real photographs, not only the
// simulator): one piece of evidence per location, a homography that a flat object can have, and
// an acceptance test that asks how likely the inliers are by chance.
//
// The acceptance test is a contrario (Moisan & Stival 2004, ORSA; Lowe 2004 7.3 asks the same
// question): under the hypothesis that the n matches are unrelated to the object, each lands
// within r of where the homography puts it with probability p = pi r^2 / A, A the area the
// object's outline covers in the image. The number of false alarms
//     NFA = tests * (n - 4) * C(n, k) * C(k, 4) * p^(k - 4)
// bounds how many detections this good chance alone would give (4 matches fit any homography);
// a detection is accepted when log10 NFA is at most recog.max_log_nfa.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <cstdint>
#include <string>
#include <span>
#include <vector>

namespace heft {

struct Correspondence {
    int scene = -1;  // scene feature index
    int row = -1;    // database feature row
    float distance = 0;  // descriptor distance (SIFT units), for choosing among duplicates
};

// OpenCV's SIFT repeats a keypoint once per dominant orientation (up to four times) and a
// database may hold a point twice: counted apart, two physical points make five "inliers". Keeps,
// closest descriptors first, one correspondence per scene location and (modelSideToo) per (view,
// model location). The image path keeps the model side for after its fit: an object shown twice
// gives each model point two right matches, one per instance.
std::vector<Correspondence> oneToOne(std::vector<Correspondence> pairs, const std::vector<cv::Point2f>& scenePoints,
                                     std::span<const cv::Point2f> rowPoints, std::span<const int64_t> rowView,
                                     bool modelSideToo = true);

struct HomographyLimits {
    double maxAnisotropy = 4;   // ratio of the local map's singular values at the outline's centre
    double maxPerspective = 4;  // ratio of the largest to the smallest local scale over the corners
    double maxScale = 16;       // the model's scale in the scene within [1/this, this] (original pixels)
    double minOutline_px = 24;  // square root of the outline's area, in working pixels of the scene
    double minInside = 0.4;     // fraction of the outline's area inside the scene image
};

// Empty when H (model pixels -> scene pixels) maps the model's rectangle to something a flat
// object seen by a camera can look like; otherwise the reason.
std::string implausibleHomography(const cv::Mat& H, cv::Size model, cv::Size scene, double scenePixelScale,
                                  const HomographyLimits& limits);

// The local scale of H at a model point: the square root of the Jacobian's determinant.
double localScale(const cv::Mat& H, cv::Point2f p);

// log10 of the number of false alarms above (n matches, k inliers, radius r and area A in the
// same pixels; tests: how many hypotheses were tried, e.g. the candidate objects).
double logNfaHomography(int n, int k, double radius_px, double area_px2, int tests);

// Convex outlines: area, the overlap of two (intersection over the smaller one's area), and the
// intersection over union that scoring uses.
double outlineArea(const std::vector<cv::Point2f>& outline);
double outlineOverlap(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b);
double outlineIoU(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b);
// The part of an outline inside the image rectangle (empty when none).
std::vector<cv::Point2f> clipToImage(const std::vector<cv::Point2f>& outline, cv::Size image);

}  // namespace heft
