#include "core/eval/statistics.h"

#include <gtest/gtest.h>

using namespace heft::eval;

TEST(Statistics, DescribePercentileAndFraction) {
    std::vector<float> v{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    Distribution d = describe(v);
    EXPECT_EQ(d.n, 10u);
    EXPECT_DOUBLE_EQ(d.mean, 5.5);
    EXPECT_NEAR(d.sd, 2.8723, 1e-4);
    EXPECT_FLOAT_EQ(percentile(v, 0.5), 6);  // nearest rank of 4.5
    EXPECT_FLOAT_EQ(percentile(v, 0.9), 9);
    EXPECT_DOUBLE_EQ(fractionWithin(v, 3), 0.3);
    EXPECT_EQ(percentile({}, 0.5), 0);
    EXPECT_EQ(describe({}).n, 0u);
}

TEST(Statistics, RobustSpreadIgnoresAMinorityOfOutliers) {
    std::vector<float> v{10, 11, 9, 10, 12, 8, 10, 1000, 2000};
    auto [median, sd] = robustSpread(v);
    EXPECT_FLOAT_EQ(median, 10);
    EXPECT_LT(sd, 3.0);  // a plain sd would be in the hundreds
    auto curve = cumulativePercent(v, 500, 1000);
    ASSERT_EQ(curve.size(), 3u);
    EXPECT_DOUBLE_EQ(curve[0].second, 0);
    EXPECT_NEAR(curve[1].second, 700.0 / 9, 1e-9);
    EXPECT_NEAR(curve[2].second, 800.0 / 9, 1e-9);
}
