#pragma once
// Evaluation against ground truth: the only code that may read a GroundTruth (it owns the key).
#include "core/calibration.h"
#include "core/eval/ground_truth_key.h"
#include "core/ground_truth.h"
#include "core/sift_features.h"
#include "core/stereo_matcher.h"

#include <opencv2/core/mat.hpp>

#include <map>
#include <vector>

namespace heft::eval {

struct StereoScore {
    size_t features = 0;    // all stereo features of the frame(s)
    size_t scored = 0;      // those whose left keypoint has a true depth / disparity
    size_t incorrect = 0;   // |disparity - true disparity| > tolerance
    double depthErrorSum = 0;       // sum over correct features of |Z - Z_true| / Z_true
    double absDepthErrorSum_m = 0;  // sum over correct features of |Z - Z_true|
    void add(const StereoScore& o);
    double incorrectRate() const { return scored ? double(incorrect) / double(scored) : 0.0; }
    double meanRelativeDepthError() const { return scored > incorrect ? depthErrorSum / double(scored - incorrect) : 0.0; }
    double meanDepthError_m() const { return scored > incorrect ? absDepthErrorSum_m / double(scored - incorrect) : 0.0; }
};

// Descriptor distances and orientation differences of corresponding and non-corresponding
// left/right SIFT pairs (the paper's Figure 3 study).
struct ThresholdSamples {
    std::vector<float> correspondingDescriptor, correspondingOrientation;
    std::vector<float> randomDescriptor, randomOrientation;
};

class Scorer {
public:
    // Simulated frames: true disparity from the rendered depth at the left keypoint.
    static StereoScore scoreStereo(const StereoFeatureSet& set, const GroundTruth& truth,
                                   const StereoCalibration& calib, double tolerance_px = 2.0);
    // Per feature: -1 unscored (no true depth), 0 correct, 1 incorrect.
    static std::vector<int8_t> classifyStereo(const StereoFeatureSet& set, const GroundTruth& truth,
                                              const StereoCalibration& calib, double tolerance_px = 2.0);
    // Real pairs with a ground-truth disparity map (Middlebury's disp0GT.pfm; inf/NaN unknown).
    static StereoScore scoreStereo(const StereoFeatureSet& set, const cv::Mat& trueDisparity,
                                   const StereoCalibration& calib, double tolerance_px = 2.0);
    // Adds the pairs of one frame: a left keypoint corresponds to the right keypoint within
    // tolerance_px of its true match on the same row band; random pairs take any other right
    // keypoint of the frame (seeded).
    static void sampleThresholds(const ImageFeatures& left, const ImageFeatures& right, const GroundTruth& truth,
                                 const StereoCalibration& calib, unsigned seed, ThresholdSamples& out,
                                 double tolerance_px = 1.0);
    // True when the depth within radius_px of pt jumps by more than 2% (or has holes): the
    // keypoint's pixel and its blob may then belong to different surfaces.
    static bool nearDepthEdge(const GroundTruth& truth, cv::Point2f pt, int radius_px = 2);
    // Ground-truth surface id at a pixel (0 outside the image).
    static uint16_t surfaceAt(const GroundTruth& truth, cv::Point2f pt);
    // The class of the surface at each left-image point (Background where no surface is known).
    static std::vector<SurfaceClass> classesAt(const GroundTruth& truth, const std::vector<Surface>& surfaces,
                                               const std::vector<cv::Point2f>& points);
    // A label mask for a test set (CV_8U): each pixel the value valueOf gives its surface (0 where
    // no surface is known). This is how evaluation turns the simulator's truth into labels.
    static cv::Mat labelMask(const GroundTruth& truth, const std::vector<Surface>& surfaces,
                             const std::map<uint16_t, uint8_t>& valueOfSurface);

private:
    static GroundTruthKey key() { return GroundTruthKey(); }
};

}  // namespace heft::eval
