#pragma once
// The classifiers of paper 2: one per feature type (Gray-SIFT, CyColor), each a Bag of Words
// vocabulary over every training view and one signature per object (its views' descriptors
// together); a view is given the object whose signature is most similar by histogram
// intersection. Fused combines the two similarities (rgbd.fused_weight_gray).
#include "core/rgbd/bag_of_words.h"
#include "core/rgbd/rgbd_features.h"

#include <string>
#include <vector>

namespace heft {

enum class RgbdFeature { Gray, CyColor, Fused };
const char* rgbdFeatureName(RgbdFeature f);

struct RgbdMatch {
    int object = -1;  // index into names()
    double similarity = 0;
    std::vector<double> similarities;  // per object
};

class RgbdClassifier {
public:
    explicit RgbdClassifier(RgbdFeatureParams params) : params_(std::move(params)) {}
    // Adds a view to an object (a new name starts a new object). Invalidates the vocabulary.
    void addView(const std::string& name, const ObjectView& view);
    // The vocabularies over all views and each object's signatures. Throws heft::Error with no views.
    void build();
    bool built() const { return built_; }
    RgbdMatch classify(const ObjectView& view, RgbdFeature feature) const;
    const std::vector<std::string>& names() const { return names_; }
    std::vector<float> signature(const ObjectView& view, RgbdFeature feature) const;  // Gray or CyColor
    const RgbdFeatureParams& params() const { return params_; }

private:
    RgbdFeatureParams params_;
    std::vector<std::string> names_;
    std::vector<cv::Mat> gray_, color_;  // per object: all its views' descriptors
    Vocabulary grayWords_, colorWords_;
    std::vector<std::vector<float>> graySig_, colorSig_;
    bool built_ = false;
};

}  // namespace heft
