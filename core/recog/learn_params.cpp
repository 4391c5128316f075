#include "core/recog/learn_params.h"

#include <algorithm>
#include <numeric>

namespace heft {

void LearnParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_LEARN_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void LearnParams::validate() const {
    const std::string prefix = "learn.";
    HEFT_LEARN_PARAMS(HEFT_PARAM_CHECK)
}

std::vector<int> strongestSpread(const std::vector<cv::KeyPoint>& keypoints, int maxFeatures, int cells) {
    std::vector<int> all(keypoints.size());
    std::iota(all.begin(), all.end(), 0);
    if (maxFeatures <= 0 || int(keypoints.size()) <= maxFeatures) return all;
    float x0 = keypoints[0].pt.x, y0 = keypoints[0].pt.y, x1 = x0, y1 = y0;
    for (const auto& k : keypoints)
        x0 = std::min(x0, k.pt.x), y0 = std::min(y0, k.pt.y), x1 = std::max(x1, k.pt.x), y1 = std::max(y1, k.pt.y);
    const cv::Rect2f box(x0, y0, std::max(1e-3f, x1 - x0), std::max(1e-3f, y1 - y0));
    // Each cell's features, strongest first.
    std::vector<std::vector<int>> cell(size_t(cells * cells));
    for (int i = 0; i < int(keypoints.size()); ++i) {
        const int cx = std::min(cells - 1, int((keypoints[size_t(i)].pt.x - box.x) / box.width * float(cells)));
        const int cy = std::min(cells - 1, int((keypoints[size_t(i)].pt.y - box.y) / box.height * float(cells)));
        cell[size_t(cy * cells + cx)].push_back(i);
    }
    auto stronger = [&](int a, int b) {
        const float ra = keypoints[size_t(a)].response, rb = keypoints[size_t(b)].response;
        return ra != rb ? ra > rb : a < b;
    };
    for (auto& c : cell) std::sort(c.begin(), c.end(), stronger);
    // Rounds: in each, every cell that has features left gives its next strongest; the round's
    // picks are taken strongest first, so that a cut inside a round keeps the better ones.
    std::vector<int> kept;
    kept.reserve(size_t(maxFeatures));
    for (size_t round = 0; int(kept.size()) < maxFeatures; ++round) {
        std::vector<int> picks;
        for (const auto& c : cell)
            if (round < c.size()) picks.push_back(c[round]);
        if (picks.empty()) break;
        std::sort(picks.begin(), picks.end(), stronger);
        for (int i : picks) {
            if (int(kept.size()) >= maxFeatures) break;
            kept.push_back(i);
        }
    }
    std::sort(kept.begin(), kept.end());
    return kept;
}

}  // namespace heft
