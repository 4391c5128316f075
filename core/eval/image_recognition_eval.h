#pragma once
// Scoring recognition on photographs against outlines (`heft recognize-eval`): precision and
// recall over (image, object instance). A detection is right when it names the object of a truth
// instance and its outline overlaps that instance's by at least the IoU threshold (each instance
// claimed once, by the strongest detection); every other detection is false; a known instance no
// detection claims is missed.
//
// Truth file (JSON; the museum set's truth.json is one):
//   {"queries": {"<image name without extension>": [
//       {"model": "<object name>" | null, "corners": [[x, y], [x, y], [x, y], [x, y], ...]}, ...]}}
// "model": null marks an object that is not in the database (nothing should be found there);
// "object" and "outline" are accepted for "model" and "corners". Outlines are in the image's own
// pixels, at least 4 points, and their convex hull is the region. An image with no entry, or with
// [], shows nothing known.
//
// "corners": null is identity-only truth (the grocery set): the photo shows that product somewhere.
// A detection naming it finds it, wherever it lies; a second detection of the same product is
// neither right nor false (a shelf shows several cartons); any other product named is false; and
// on a photo of a product that is not in the database any detection is false.
#include "core/recog/recognizer.h"

#include <opencv2/core/types.hpp>

#include <string>
#include <vector>

namespace heft {

struct TruthInstance {
    std::string object;  // empty: not among the database's objects
    std::vector<cv::Point2f> outline;  // empty: identity-only truth (anywhere in the image)
};

struct TruthImage {
    std::string name;  // the truth file's key
    std::string path;  // the image file found for it
    std::vector<TruthInstance> instances;
};

// Reads a truth file and finds each image in imagesDir (name + .jpg, .jpeg, .png, .bmp, .tif,
// .tiff, .webp). Throws heft::Error naming the file, the image and what is wrong: unreadable
// JSON, an image that is not there, an outline of fewer than 4 points or non-numbers, an object
// the database does not hold.
std::vector<TruthImage> loadImageTruth(const std::string& truthPath, const std::string& imagesDir,
                                       const std::vector<std::string>& databaseObjects);

// How the truth scores: "outline" (every instance has one: IoU), "identity" (none has), or "mixed".
std::string truthScoring(const std::vector<TruthImage>& images);

// The truth as it stands for a database without the objects in `leftOut`: their instances become
// "not among the models" (a detection on them is false).
std::vector<TruthImage> withObjectsUnknown(std::vector<TruthImage> images, const std::vector<std::string>& leftOut);

// Truth from a labelled test set (the labelling mode): each object's mask gives its outline (the
// convex hull of its pixels). Objects the database does not hold are "not among the models".
TruthImage truthFromLabels(const std::string& name, const cv::Mat& labels,
                           const std::vector<std::pair<int, std::string>>& objectClasses,
                           const std::vector<std::string>& databaseObjects);

struct ScoredDetection {
    std::string object;
    std::vector<cv::Point2f> outline;
    int inliers = 0;
    double logNfa = 0;
    int truth = -1;   // the truth instance it claims, -1 none
    double iou = 0;   // with that instance, or the best IoU with any instance
    bool correct = false;
    bool duplicate = false;  // identity truth: another detection of a product already found (neither)
};

struct ImageScore {
    std::string name;
    std::vector<ScoredDetection> detections;
    std::vector<int> missed;          // known truth instances no detection claims
    std::vector<int> unknownCovered;  // unknown instances (not in the database) a detection lies on
    int known = 0;
};

// detections: best first (as Recognition gives them).
ImageScore scoreImage(const TruthImage& truth, const std::vector<Detection>& detections, double minIoU);

struct EvalTotals {
    int images = 0, knownInstances = 0, unknownInstances = 0;
    int detections = 0, correct = 0, falseDetections = 0, missed = 0, unknownCovered = 0;
    int duplicates = 0;  // of the detections, neither right nor false (identity truth)
    double precision() const { return correct + falseDetections ? double(correct) / (correct + falseDetections) : 1.0; }
    double recall() const { return knownInstances ? double(correct) / knownInstances : 1.0; }
};
void addScore(EvalTotals& totals, const TruthImage& truth, const ImageScore& score);

}  // namespace heft
