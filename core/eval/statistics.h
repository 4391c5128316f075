#pragma once
// Summary statistics of the threshold studies (the paper's Figures 3 and 4): mean and sd,
// percentiles, robust spread, cumulative curves.
#include <cstddef>
#include <utility>
#include <vector>

namespace heft::eval {

struct Distribution {
    double mean = 0, sd = 0;  // population sd
    size_t n = 0;
};
Distribution describe(const std::vector<float>& v);
// The q-quantile (0..1) by nearest rank; 0 for no samples.
double percentile(std::vector<float> v, double q);
// The median (the mean of the middle two for an even count); NaN for no samples.
double median(std::vector<double> v);
// The share of samples at or below t.
double fractionWithin(const std::vector<float>& v, double t);
// Median and robust sd (1.4826 x the median absolute deviation): a Gaussian's mean and sd, untouched
// by a minority of outliers.
std::pair<double, double> robustSpread(const std::vector<float>& v);
// (threshold, percent of samples at or below it) for thresholds 0, step, ..., max: Figure 3's curves.
std::vector<std::pair<double, double>> cumulativePercent(const std::vector<float>& v, double step, double max);

}  // namespace heft::eval
