// Algorithm 1 on hand-made keypoints whose right answers are known.
#include "core/stereo_matcher.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <random>

using namespace heft;

namespace {

struct Builder {
    std::mt19937 rng{42};
    cv::Mat base(int n = 128) {
        cv::Mat d(1, n, CV_32F);
        std::normal_distribution<float> g(0, 1);
        for (int i = 0; i < n; ++i) d.at<float>(i) = g(rng);
        return d * (512.0 / cv::norm(d));
    }
    // A descriptor exactly `distance` away from `from`.
    cv::Mat near(const cv::Mat& from, double distance) {
        cv::Mat u = base();
        u *= distance / cv::norm(u);
        return from + u;
    }
};

void add(ImageFeatures& f, float x, float y, float angle, const cv::Mat& desc, float size = 4.f) {
    f.keypoints.emplace_back(cv::Point2f(x, y), size, angle);
    f.descriptors.push_back(desc);
}

StereoCalibration calib() { return StereoCalibration::rectified({640, 480}, 500, 500, 319.5, 239.5, 0.12); }

StereoFeatureSet match(const ImageFeatures& l, const ImageFeatures& r, StereoParams p = {}) {
    return StereoMatcher(p, calib()).match(l, r);
}

}  // namespace

TEST(StereoMatcher, MatchesOnTheRowAndTriangulates) {
    Builder b;
    ImageFeatures l, r;
    cv::Mat d = b.base();
    add(l, 400, 200, 30, d);
    add(r, 340, 200.4f, 31, b.near(d, 100));
    auto out = match(l, r);
    ASSERT_EQ(out.features.size(), 1u);
    EXPECT_NEAR(out.features[0].disparity(), 60, 1e-4);
    EXPECT_NEAR(out.features[0].position_m.z(), 1.0, 1e-6);
    EXPECT_NEAR(out.features[0].descriptorDistance, 100, 0.01);
    EXPECT_EQ(out.descriptors.rows, 1);
}

TEST(StereoMatcher, EpipolarBandAndPositiveDisparity) {
    Builder b;
    cv::Mat d = b.base();
    ImageFeatures l;
    add(l, 400, 200, 30, d);
    ImageFeatures offRow, negative, tooFar, inBand;
    add(offRow, 350, 201.6f, 30, d);   // 1.6 px off the row: outside the 1 px band
    add(negative, 410, 200, 30, d);    // right of the left feature: negative disparity
    add(tooFar, 100, 200, 30, d);      // 300 px disparity: beyond the 256 px limit
    add(inBand, 350, 200.9f, 30, d);   // 0.9 px off: inside
    EXPECT_TRUE(match(l, offRow).features.empty());
    EXPECT_TRUE(match(l, negative).features.empty());
    EXPECT_TRUE(match(l, tooFar).features.empty());
    EXPECT_EQ(match(l, inBand).features.size(), 1u);
    StereoParams p;
    p.max_disparity_px = 40;
    EXPECT_TRUE(match(l, inBand, p).features.empty());  // 50 px > 40 px limit
}

TEST(StereoMatcher, OrientationThresholdIs13Degrees) {
    Builder b;
    cv::Mat d = b.base();
    ImageFeatures l, in, out, wrap;
    add(l, 400, 200, 100, d);
    add(in, 350, 200, 112.9f, b.near(d, 50));
    add(out, 350, 200, 113.1f, b.near(d, 50));
    EXPECT_EQ(match(l, in).features.size(), 1u);
    EXPECT_TRUE(match(l, out).features.empty());
    ImageFeatures l2;
    add(l2, 400, 200, 359, d);
    add(wrap, 350, 200, 1, b.near(d, 50));  // 2 degrees across the wrap
    auto w = match(l2, wrap);
    ASSERT_EQ(w.features.size(), 1u);
    EXPECT_NEAR(w.features[0].orientationDifference, 2, 1e-3);
}

TEST(StereoMatcher, DescriptorThresholdIs300) {
    Builder b;
    cv::Mat d = b.base();
    ImageFeatures l, in, out;
    add(l, 400, 200, 10, d);
    add(in, 350, 200, 10, b.near(d, 299));
    add(out, 350, 200, 10, b.near(d, 301));
    EXPECT_EQ(match(l, in).features.size(), 1u);
    EXPECT_TRUE(match(l, out).features.empty());
}

TEST(StereoMatcher, NearestDescriptorIsChosenThenTested) {
    Builder b;
    cv::Mat d = b.base();
    ImageFeatures l, r;
    add(l, 400, 200, 10, d);
    add(r, 380, 200, 10, b.near(d, 200));   // farther in descriptor space, right orientation
    add(r, 350, 200, 40, b.near(d, 120));   // nearest, but 30 degrees off
    // The paper takes the nearest and then tests it: no stereo feature.
    EXPECT_TRUE(match(l, r).features.empty());
    // Improved mode gates by orientation first and finds the other one.
    StereoParams p;
    p.mode = "improved";
    p.uniqueness_ratio = 1.0;
    auto out = match(l, r, p);
    ASSERT_EQ(out.features.size(), 1u);
    EXPECT_NEAR(out.features[0].disparity(), 20, 1e-4);

    ImageFeatures r2;
    add(r2, 380, 200, 10, b.near(d, 200));
    add(r2, 350, 200, 12, b.near(d, 120));
    auto nearest = match(l, r2);
    ASSERT_EQ(nearest.features.size(), 1u);
    EXPECT_NEAR(nearest.features[0].disparity(), 50, 1e-4);
}

TEST(StereoMatcher, ImprovedModeUniquenessAndLeftRightCheck) {
    Builder b;
    cv::Mat d = b.base();
    ImageFeatures l, r;
    add(l, 400, 200, 10, d);
    add(r, 350, 200, 10, b.near(d, 100));
    add(r, 300, 200, 10, b.near(d, 104));  // ratio 0.96: ambiguous
    StereoParams p;
    p.mode = "improved";
    EXPECT_EQ(match(l, r).features.size(), 1u);     // the paper does not care
    EXPECT_TRUE(match(l, r, p).features.empty());   // improved refuses the ambiguity
    p.uniqueness_ratio = 0.99;
    EXPECT_EQ(match(l, r, p).features.size(), 1u);

    // Left-right: two left features both find the same right one; it prefers the second.
    ImageFeatures l2, r2;
    cv::Mat e = b.base();
    add(l2, 400, 200, 10, b.near(e, 150));
    add(l2, 420, 200, 10, b.near(e, 10));
    add(r2, 350, 200, 10, e);
    StereoParams q;
    q.mode = "improved";
    auto out = match(l2, r2, q);
    ASSERT_EQ(out.features.size(), 1u);
    EXPECT_EQ(out.features[0].leftIndex, 1);
    EXPECT_EQ(match(l2, r2).features.size(), 2u);  // paper mode keeps both
}

TEST(StereoMatcher, RejectsBadParameters) {
    StereoParams p;
    p.mode = "fancy";
    EXPECT_THROW(StereoMatcher(p, calib()), std::exception);
    StereoParams q;
    q.max_disparity_px = -1;
    EXPECT_THROW(StereoMatcher(q, calib()), std::exception);
}

TEST(StereoMatcher, ManyFeaturesUseRowBucketsNotAllPairs) {
    // 1500 x 1500 features: each left one has exactly one twin in the right image.
    Builder b;
    ImageFeatures l, r;
    std::uniform_real_distribution<float> ux(100, 600), uy(0, 479);
    for (int i = 0; i < 1500; ++i) {
        cv::Mat d = b.base();
        float x = ux(b.rng), y = uy(b.rng);
        add(l, x, y, 45, d);
        add(r, x - 30, y, 46, b.near(d, 80));
    }
    auto out = match(l, r);
    size_t right = 0;
    for (const auto& f : out.features) right += std::abs(f.disparity() - 30) < 1e-3;
    EXPECT_GE(right, 1490u);  // the cost is measured by heft_bench (BM_MatchRowBuckets)
}

namespace {

// A textured pair whose right image is the left shifted by a known fractional disparity, and
// keypoints on a grid whose right twins sit at the rounded disparity (SIFT's whole-pixel guess).
struct ShiftedPair {
    cv::Mat left, right;
    ImageFeatures l, r;
    static constexpr float kDisparity = 20.4f;
    ShiftedPair() {
        cv::Mat noise(480, 640, CV_8U);
        cv::randu(noise, 0, 256);
        cv::GaussianBlur(noise, left, {0, 0}, 1.5);
        cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -kDisparity, 0, 1, 0);
        cv::warpAffine(left, right, shift, left.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
        Builder b;
        for (int y = 40; y < 440; y += 40)
            for (int x = 300; x < 600; x += 30) {
                cv::Mat d = b.base();
                add(l, float(x), float(y), 30, d);
                add(r, float(x) - 20, float(y), 30, b.near(d, 50));
            }
    }
};

// The sub-pixel refinement as the matcher defines it, through OpenCV's own normalised correlation.
float refinedByOpenCv(const cv::Mat& L, const cv::Mat& R, cv::Point2f pl, float xr, int halfWin, int search) {
    int cy = int(std::lround(pl.y)), cx = int(std::lround(pl.x)), cxr = int(std::lround(xr - (pl.x - float(cx))));
    cv::Mat scores;
    cv::matchTemplate(R(cv::Rect(cxr - halfWin - search, cy - halfWin, 2 * halfWin + 1 + 2 * search, 2 * halfWin + 1)),
                      L(cv::Rect(cx - halfWin, cy - halfWin, 2 * halfWin + 1, 2 * halfWin + 1)), scores, cv::TM_CCOEFF_NORMED);
    const float* s = scores.ptr<float>(0);
    int best = int(std::max_element(s, s + scores.cols) - s);
    float a = s[best - 1], c = s[best + 1], denom = a - 2 * s[best] + c;
    return float(cxr - search + best) + (denom < 0 ? 0.5f * (a - c) / denom : 0.f) + (pl.x - float(cx));
}

}  // namespace

TEST(StereoMatcher, ImprovedModeRefinesTheDisparityAsOpenCvsCorrelationWould) {
    ShiftedPair pair;
    StereoParams p;
    p.mode = "improved";
    auto out = StereoMatcher(p, calib()).match(pair.l, pair.r, pair.left, pair.right);
    ASSERT_GE(out.features.size(), pair.l.keypoints.size() * 9 / 10);  // a clean shift: nearly all kept
    for (const auto& f : out.features) {
        EXPECT_NEAR(f.disparity(), ShiftedPair::kDisparity, 0.15);
        EXPECT_NEAR(f.xRight, refinedByOpenCv(pair.left, pair.right, f.left.pt, f.right.pt.x, p.patch_half_size_px, 3), 1e-3);
    }
}

TEST(StereoMatcher, MatchingOnSeveralCoresGivesTheSameFeaturesAsOnOne) {
    ShiftedPair pair;
    StereoParams p;
    p.mode = "improved";
    const StereoMatcher matcher(p, calib());
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    auto one = matcher.match(pair.l, pair.r, pair.left, pair.right);
    cv::setNumThreads(std::max(threads, 2));
    auto several = matcher.match(pair.l, pair.r, pair.left, pair.right);
    cv::setNumThreads(threads);
    ASSERT_EQ(one.features.size(), several.features.size());
    for (size_t i = 0; i < one.features.size(); ++i) {
        EXPECT_EQ(one.features[i].leftIndex, several.features[i].leftIndex);
        EXPECT_EQ(one.features[i].xRight, several.features[i].xRight);
    }
    EXPECT_EQ(cv::norm(one.descriptors, several.descriptors, cv::NORM_INF), 0.0);
}
