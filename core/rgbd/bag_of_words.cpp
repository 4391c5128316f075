#include "core/rgbd/bag_of_words.h"

#include "core/error.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <limits>

namespace heft {

Vocabulary Vocabulary::train(const cv::Mat& descriptors, int words, int seed) {
    if (descriptors.empty()) throw Error("Bag of Words: no training descriptors to build a vocabulary from");
    Vocabulary v;
    cv::Mat data;
    descriptors.convertTo(data, CV_32F);
    if (data.rows <= words) {
        v.words_ = data.clone();
        return v;
    }
    cv::Mat labels;
    cv::RNG saved = cv::theRNG();
    cv::theRNG().state = uint64_t(seed) * 6364136223846793005ull + 1;  // k-means++ draws from it
    cv::kmeans(data, words, labels, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 1e-3), 1,
               cv::KMEANS_PP_CENTERS, v.words_);
    cv::theRNG() = saved;
    return v;
}

std::vector<float> Vocabulary::signature(const cv::Mat& descriptors) const {
    std::vector<float> h(size_t(size()), 0.f);
    if (descriptors.empty() || words_.empty()) return h;
    cv::Mat d;
    descriptors.convertTo(d, CV_32F);
    // Squared distances to every word as |d|^2 - 2 d.w + |w|^2, one matrix product.
    cv::Mat wn, dn;
    cv::reduce(words_.mul(words_), wn, 1, cv::REDUCE_SUM);
    cv::reduce(d.mul(d), dn, 1, cv::REDUCE_SUM);
    cv::Mat cross = d * words_.t();
    for (int i = 0; i < d.rows; ++i) {
        const float* c = cross.ptr<float>(i);
        int best = 0;
        float bestD = std::numeric_limits<float>::max();
        for (int w = 0; w < words_.rows; ++w) {
            float dist = dn.at<float>(i) - 2 * c[w] + wn.at<float>(w);
            if (dist < bestD) bestD = dist, best = w;
        }
        h[size_t(best)] += 1.f;
    }
    for (auto& x : h) x /= float(d.rows);
    return h;
}

double histogramIntersection(const std::vector<float>& h, const std::vector<float>& k) {
    double s = 0;
    for (size_t i = 0; i < h.size() && i < k.size(); ++i) s += std::min(h[i], k[i]);
    return s;
}

}  // namespace heft
