#pragma once
// How an object is learned from an image (heft learn-image, the window's image learning): which of
// the image's SIFT features its view keeps. A reference keeps all its features by default; a
// cap keeps the strongest, spread over the image, so that a library of thousands opens and
// searches in the memory and time of one (issue 44). The stereo teaching path keeps what it has.
// A reference learned before the cap keeps what it has; `--set learn.max_features=0` learns all.
#include "core/params.h"

#include <opencv2/core/types.hpp>

#include <vector>

namespace heft {

#define HEFT_LEARN_PARAMS(X)                                                                                          \
    X(int, max_features, 500, inRange(0, 1000000), "count",                                                           \
      "Features an image-learned view keeps at most: the strongest by response, spread over a grid of the image "     \
      "(0: all). 500 recognises the shared museum and grocery sets as all features do, from an eighth of them "       \
      "(docs/results.md) [bound: as sift.max_features]")                                                              \
    X(int, spread_cells, 8, inRange(1, 64), "count",                                                                  \
      "The cap's grid: cells along each side of the object's region, taken in turn strongest first [bound: beyond 64 a cell holds a handful of features]")

struct LearnParams {
    HEFT_LEARN_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "learn.");
    void validate() const;
};

// The indices of the features a capped view keeps: all when there are at most `maxFeatures` (or
// it is 0); otherwise the strongest of each cell of a cells x cells grid over the keypoints' box
// in turn (the strongest cell's first), until `maxFeatures` are taken, in index order.
std::vector<int> strongestSpread(const std::vector<cv::KeyPoint>& keypoints, int maxFeatures, int cells);

}  // namespace heft
