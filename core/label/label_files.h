#pragma once
// Ground-truth labels of test images as files other tools can use: an 8-bit PNG mask per image
// (the value of each pixel names its class) and a JSON beside it naming the classes.
//   NAME.png   CV_8U, the image's size
//   NAME.json  {"image": NAME, "mask": "NAME.png", "width", "height", "labelled_by", "classes":
//              {"0": {"kind": "background"}, "1": {"kind": "arm"}, "2": {"kind": "object", "object": "mug"}}}
#include "core/db/records.h"

#include <opencv2/core/mat.hpp>

#include <map>
#include <string>
#include <vector>

namespace heft {

// The class values Heft's labelling uses: 0 background, 1 arm, 2 + k the k-th object.
constexpr int kBackgroundClass = 0, kArmClass = 1, kFirstObjectClass = 2;

// Writes NAME.png and NAME.json into dir for every labelled image; returns how many.
int exportLabels(const std::vector<db::TestImage>& images, const std::string& dir);

struct LabelFile {
    std::string image;  // the test image's name
    cv::Mat mask;
    std::map<int, db::LabelClass> classes;
    std::string labelledBy;
};

// Reads every *.json (with its PNG) in dir. Throws heft::Error naming the file on a missing or
// unreadable mask, a mask that is not 8-bit, a mask whose size differs from the JSON's, a class
// value in the mask the JSON does not name, or a class kind other than background/arm/object.
std::vector<LabelFile> readLabelFiles(const std::string& dir);

// The fraction of `points` at which the two masks give the same class (value), each point
// rounded to its pixel. Masks must have the same size.
double labelAgreement(const cv::Mat& a, const cv::Mat& b, const std::vector<cv::Point2f>& points);

}  // namespace heft
