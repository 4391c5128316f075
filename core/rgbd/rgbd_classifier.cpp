#include "core/rgbd/rgbd_classifier.h"

#include "core/error.h"

#include <algorithm>

namespace heft {

const char* rgbdFeatureName(RgbdFeature f) {
    switch (f) {
        case RgbdFeature::Gray: return "gray";
        case RgbdFeature::CyColor: return "cycolor";
        case RgbdFeature::Fused: return "fused";
    }
    return "?";
}

void RgbdClassifier::addView(const std::string& name, const ObjectView& view) {
    auto it = std::find(names_.begin(), names_.end(), name);
    size_t i = size_t(it - names_.begin());
    if (it == names_.end()) {
        names_.push_back(name);
        gray_.emplace_back();
        color_.emplace_back();
    }
    if (!view.gray.empty()) gray_[i].push_back(view.gray);
    if (!view.color.empty()) color_[i].push_back(view.color);
    built_ = false;
}

void RgbdClassifier::build() {
    if (names_.empty()) throw Error("no object has been learned yet");
    cv::Mat allGray, allColor;
    for (size_t i = 0; i < names_.size(); ++i) {
        if (gray_[i].empty()) throw Error("object '" + names_[i] + "' has no features (an untextured view?)");
        allGray.push_back(gray_[i]);
        allColor.push_back(color_[i]);
    }
    grayWords_ = Vocabulary::train(allGray, params_.vocabulary_gray, params_.kmeans_seed);
    colorWords_ = Vocabulary::train(allColor, params_.vocabulary_color, params_.kmeans_seed + 1);
    graySig_.clear(), colorSig_.clear();
    for (size_t i = 0; i < names_.size(); ++i) {
        graySig_.push_back(grayWords_.signature(gray_[i]));
        colorSig_.push_back(colorWords_.signature(color_[i]));
    }
    built_ = true;
}

std::vector<float> RgbdClassifier::signature(const ObjectView& view, RgbdFeature f) const {
    return f == RgbdFeature::CyColor ? colorWords_.signature(view.color) : grayWords_.signature(view.gray);
}

RgbdMatch RgbdClassifier::classify(const ObjectView& view, RgbdFeature feature) const {
    if (!built_) throw Error("the classifier is not built (learn objects, then build)");
    RgbdMatch m;
    std::vector<float> g = grayWords_.signature(view.gray), c = colorWords_.signature(view.color);
    double w = params_.fused_weight_gray;
    for (size_t i = 0; i < names_.size(); ++i) {
        double sg = histogramIntersection(g, graySig_[i]), sc = histogramIntersection(c, colorSig_[i]);
        double s = feature == RgbdFeature::Gray ? sg : feature == RgbdFeature::CyColor ? sc : w * sg + (1 - w) * sc;
        m.similarities.push_back(s);
        if (s > m.similarity || m.object < 0) m.similarity = s, m.object = int(i);
    }
    return m;
}

}  // namespace heft
