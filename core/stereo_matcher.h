#pragma once
// Algorithm 1 of Sushkov & Sammut (2011): stereo SIFT features. For each left feature, the right
// features on its epipolar line (a row band of the rectified pair, positive disparity within a
// limit); the nearest by descriptor distance is accepted when the orientation difference and the
// descriptor distance are both within their thresholds; the pair is triangulated.
// "paper" mode is exactly that; "improved" adds a uniqueness ratio, a left-right consistency
// check, disparity limits from the workspace depth and sub-pixel refinement of the disparity.
#include "core/calibration.h"
#include "core/params.h"
#include "core/sift_features.h"

#include <Eigen/Core>

#include <vector>

namespace heft {

#define HEFT_STEREO_PARAMS(X)                                                                                  \
    X(std::string, mode, "paper", oneOf("paper|improved"), "", "paper: Algorithm 1 as published; improved: adds the checks below")     \
    X(double, orientation_threshold_deg, 13.0, inRange(0, 180), "deg",                                                         \
      "Max left/right SIFT orientation difference (paper: mean 3.7 + 3 x sd 3.1)")                            \
    X(double, descriptor_threshold, 300.0, inRange(0, 1024), "SIFT units",                                                      \
      "Max left/right descriptor distance (paper: 90% of corresponding pairs lie below) [bound: SIFT descriptors of norm 512 lie at most 725 apart]")                     \
    X(double, row_tolerance_px, 1.0, inRange(0, 100), "px", "Half-height of the epipolar band around the left feature's row [bound: a wider band is no epipolar constraint]")  \
    X(double, min_disparity_px, 0.0, inRange(0, 16384), "px", "Disparity must exceed this (positive disparity) [bound: the widest image]")                 \
    X(double, max_disparity_px, 256.0, aboveUpTo(0, 16384), "px", "Largest disparity searched [bound: the widest image]")                                    \
    X(double, improved_orientation_threshold_deg, 20.0, inRange(0, 180), "deg",                                                \
      "improved: orientation gate (looser: the geometric checks below guard correctness)")                    \
    X(double, improved_descriptor_threshold, 400.0, inRange(0, 1024), "SIFT units", "improved: descriptor gate [bound: as stereo.descriptor_threshold]")               \
    X(double, improved_row_tolerance_px, 1.5, inRange(0, 100), "px", "improved: half-height of the epipolar band [bound: as stereo.row_tolerance_px]")            \
    X(double, uniqueness_ratio, 0.95, aboveUpTo(0, 1), "1", "improved: nearest / second-nearest descriptor distance below this") \
    X(bool, left_right_check, true, noLimit(), "", "improved: the right feature's nearest left feature must be this one") \
    X(bool, subpixel, true, noLimit(), "", "improved: refine the disparity by patch correlation along the row")         \
    X(int, patch_half_size_px, 3, inRange(1, 32), "px", "improved: half size of the correlation patch (7x7 for 3)")             \
    X(double, min_patch_correlation, 0.7, inRange(-1, 1), "1", "improved: least peak NCC of the patches (rejects depth edges)") \
    X(double, disparity_agreement_px, 1.5, inRange(0, 1000), "px",                                                              \
      "improved: block matching at the keypoint over the whole disparity range must agree (0: off) [bound: beyond the disparities searched]")          \
    X(int, edge_probe_outliers, 0, inRange(0, 4), "count", "improved: how many of the four probes may disagree")                \
    X(double, edge_probe_px, 3.0, inRange(0, 64), "px", "improved: also block-match this far left/right/up/down of the keypoint (0: off) [bound: a probe farther than this is another surface]") \
    X(double, min_depth_m, 0.0, inRange(0, 1000), "m", "improved: nearest depth of interest, limits disparity (0: none) [bound: a kilometre, beyond any table top]")      \
    X(double, max_depth_m, 0.0, inRange(0, 1000), "m", "improved: farthest depth of interest, limits disparity (0: none) [bound: a kilometre, beyond any table top]")

struct StereoParams {
    HEFT_STEREO_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "stereo.");
    bool improved() const { return mode == "improved"; }
    void validate() const;  // throws heft::Error on an unknown mode or inconsistent limits
};

struct StereoFeature {
    cv::KeyPoint left;
    cv::KeyPoint right;
    float xRight = 0;                 // right x used for triangulation (sub-pixel refined when on)
    float descriptorDistance = 0;     // SIFT units
    float orientationDifference = 0;  // degrees, in [0, 180]
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // left camera frame: x right, y down, z forward
    int leftIndex = -1;
    int rightIndex = -1;
    double disparity() const { return left.pt.x - xRight; }
};

struct StereoFeatureSet {
    std::vector<StereoFeature> features;
    cv::Mat descriptors;  // row i: the left descriptor of features[i]
    size_t leftCount = 0, rightCount = 0;
    double siftLeft_ms = 0, siftRight_ms = 0, sift_ms = 0, match_ms = 0;
};

// The part of each image of a rectified pair that SIFT looks at (full-image pixel coordinates).
// A rectangle of zero area means nothing there can matter: no features.
struct StereoRegions {
    cv::Rect left, right;
};

// Smallest difference between two angles in degrees, in [0, 180].
double orientationDifference(double a_deg, double b_deg);

class StereoMatcher {
public:
    StereoMatcher(StereoParams params, StereoCalibration calibration);
    // Images are needed only for sub-pixel refinement (improved mode); may be empty otherwise.
    StereoFeatureSet match(const ImageFeatures& left, const ImageFeatures& right, const cv::Mat& leftImage = {},
                           const cv::Mat& rightImage = {}) const;
    const StereoParams& params() const { return params_; }
    const StereoCalibration& calibration() const { return calib_; }

private:
    StereoParams params_;
    StereoCalibration calib_;
};

// SIFT on both images plus matching: the whole of Algorithm 1 for one rectified frame.
class StereoFeatureExtractor {
public:
    StereoFeatureExtractor(SiftParams sift, StereoParams stereo, StereoCalibration calibration);
    // With regions, SIFT searches only those parts of the images (matching still sees whole rows).
    StereoFeatureSet process(const cv::Mat& left, const cv::Mat& right, const StereoRegions* regions = nullptr) const;
    const StereoMatcher& matcher() const { return matcher_; }
    const SiftExtractor& sift() const { return sift_; }

private:
    SiftExtractor sift_;
    StereoMatcher matcher_;
};

}  // namespace heft
