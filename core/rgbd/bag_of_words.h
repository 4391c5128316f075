#pragma once
// Bag of Words signatures (paper 2, eq. 4.1-4.2): a vocabulary of visual words by k-means over
// training descriptors, an object's descriptors binned to their nearest word as an L1-normalised
// histogram, and histogram intersection as the similarity of two signatures.
#include <opencv2/core/mat.hpp>

#include <vector>

namespace heft {

class Vocabulary {
public:
    Vocabulary() = default;
    // k-means (k-means++ seeding, seeded RNG: the same descriptors give the same words). Fewer
    // descriptors than words: every descriptor is a word. Throws heft::Error when there are none.
    static Vocabulary train(const cv::Mat& descriptors, int words, int seed);
    int size() const { return words_.rows; }
    const cv::Mat& words() const { return words_; }
    // L1-normalised histogram of nearest words (all zero for no descriptors).
    std::vector<float> signature(const cv::Mat& descriptors) const;

private:
    cv::Mat words_;  // CV_32F, one word per row
};

// Sum of min(h_i, k_i) of two L1-normalised histograms: 1 for equal ones, 0 for disjoint ones.
double histogramIntersection(const std::vector<float>& h, const std::vector<float>& k);

}  // namespace heft
