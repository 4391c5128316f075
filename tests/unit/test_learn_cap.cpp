// The cap on an image-learned view's features (learn.max_features, issue 44): the strongest, but
// spread over the object, and all of them when there are no more than the cap.
#include "core/recog/learn_params.h"

#include <gtest/gtest.h>

#include <set>

using namespace heft;

namespace {

cv::KeyPoint at(float x, float y, float response) { return cv::KeyPoint(x, y, 3.f, 0.f, response); }

}  // namespace

TEST(LearnCap, KeepsEveryFeatureUnderTheCap) {
    std::vector<cv::KeyPoint> k{at(1, 1, 0.1f), at(5, 5, 0.2f), at(9, 9, 0.3f)};
    EXPECT_EQ(strongestSpread(k, 0, 8), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(strongestSpread(k, 3, 8), (std::vector<int>{0, 1, 2}));
    EXPECT_TRUE(strongestSpread({}, 10, 8).empty());
}

TEST(LearnCap, TheStrongestSpreadOverTheObjectNotPiledInOneCorner) {
    // 100 strong features in the top-left corner, 4 weak ones in each of the three other quarters.
    std::vector<cv::KeyPoint> k;
    for (int i = 0; i < 100; ++i) k.push_back(at(float(i % 10), float(i / 10), 1.0f + 0.01f * float(i)));
    for (float x : {60.f, 95.f})
        for (float y : {60.f, 95.f}) k.push_back(at(x, y, 0.01f)), k.push_back(at(x, y - 50, 0.01f)), k.push_back(at(x - 50, y, 0.01f));
    const auto kept = strongestSpread(k, 20, 2);
    ASSERT_EQ(kept.size(), 20u);
    int corner = 0;
    for (int i : kept) corner += i < 100;
    EXPECT_LT(corner, 20) << "only the corner's features were kept";
    EXPECT_EQ(20 - corner, 12) << "each other quarter gives all its features before the corner runs on";
    // Within the corner, the strongest first (the highest indices are the strongest).
    std::set<int> inCorner;
    for (int i : kept)
        if (i < 100) inCorner.insert(i);
    for (int i : inCorner) EXPECT_GE(i, 100 - int(inCorner.size())) << i;
    // In index order, each once.
    for (size_t j = 1; j < kept.size(); ++j) EXPECT_LT(kept[j - 1], kept[j]);
}

TEST(LearnCap, OneCellIsTheStrongestByResponse) {
    std::vector<cv::KeyPoint> k;
    for (int i = 0; i < 50; ++i) k.push_back(at(float(i), float(i), float((i * 37) % 50)));
    const auto kept = strongestSpread(k, 5, 1);
    std::set<float> responses;
    for (int i : kept) responses.insert(k[size_t(i)].response);
    EXPECT_EQ(responses, (std::set<float>{45, 46, 47, 48, 49}));
}
