#pragma once
// Scoring recognition on a labelled test set (paper 1, Figure 8): the fraction of each image's
// object features matched to the right object, and the fraction of its background (and arm)
// features matched to any object, with 95% confidence intervals across images. One scorer for
// `heft experiment fig8`, `heft compare` and the GUI's comparison view, so they agree.
#include "core/db/records.h"
#include "core/recog/recognizer.h"
#include "core/sift_features.h"
#include "core/stereo_matcher.h"
#include "core/teach/refiner.h"

#include <string>
#include <vector>

namespace heft {

// A test image's scene features and what its labels say each one is.
struct TestFrame {
    std::string name;
    SceneFeatures scene;
    std::vector<std::string> truthObject;  // per feature: the object, "" for background or arm
    std::vector<uint8_t> onArm;            // per feature: labelled arm
    std::vector<float> objectDistance_px;  // per feature: to the nearest object-labelled pixel
};

// Stereo features when the image has a right image and a calibration, plain SIFT otherwise.
TestFrame prepareTestFrame(const db::TestImage& image, const SiftParams& sift, const StereoParams& stereo);
// The rectified calibration JSON a stereo test image carries.
std::string rectifiedCalibrationJson(double fx, double fy, double cx, double cy, double baseline_m);

struct MeanCi {
    double mean = 0, lo = 0, hi = 0;  // 95% normal interval of the mean across images
    int n = 0;
};
MeanCi meanCi(const std::vector<double>& values);

struct ObjectScore {
    std::string object;
    int features = 0, matchedRight = 0, matchedWrong = 0;
    int images = 0, detectedIn = 0;  // images it is in / of them, where it was detected (geometry)
};

// "Matched" is the recognizer's answer (Recognition::recognizedObject: Lowe's method whole, ratio
// test, pose and top-down matching); the ratio test alone and the inliers alone are kept beside it.
struct TestSetScore {
    MeanCi detected;           // per image: object features recognised as the right object / object features
    MeanCi detectedConfirmed;  // the same, counting only inliers of accepted detections
    MeanCi detectedRatioOnly;  // the same, counting every match of the ratio test (no geometry)
    double falseRate = 0;      // background and arm features recognised as any object / those features (pooled)
    MeanCi falsePerImage;
    double falseConfirmedRate = 0;  // background and arm features that are inliers of an accepted detection
    int falseConfirmed = 0;
    double falseRatioOnlyRate = 0;  // background and arm features the ratio test matches to any object
    int falseRatioOnly = 0;
    int objectFeatures = 0, backgroundFeatures = 0, falseMatches = 0, wrongObject = 0;
    int falseDetections = 0;   // detections of an object the image does not show
    int falseOnArm = 0;        // false matches on arm-labelled features
    int falseNearObject = 0;   // false matches within kNearObject_px of an object's outline
    static constexpr float kNearObject_px = 8.f;
    std::vector<ObjectScore> perObject;
    std::vector<std::vector<int>> confusion;  // [true object][detected object] over images, names = confusionNames
    std::vector<std::string> confusionNames;
    double meanRecognition_ms = 0;
};

// One frame's counts behind the set's figures, with the recognizer's answer (its detections and
// poses), for callers that report per image without recognising it again.
struct FrameScore {
    int objectFeatures = 0, recognisedRight = 0, backgroundFeatures = 0, falseMatches = 0;
    Recognition recognition;
};

TestSetScore scoreTestSet(const Recognizer& recognizer, const std::vector<TestFrame>& frames,
                          std::vector<FrameScore>* perFrame = nullptr);

// The object features of these taught objects, their first maxSnapshots snapshots each (0: all),
// as recognition needs them (in-memory databases of experiments).
db::ObjectFeatureSet featureSetOf(const std::vector<TaughtObject>& objects, int maxSnapshots = 0,
                                  const cv::Mat& negatives = {});

}  // namespace heft
