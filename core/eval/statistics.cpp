#include "core/eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace heft::eval {

Distribution describe(const std::vector<float>& v) {
    Distribution d;
    d.n = v.size();
    if (v.empty()) return d;
    d.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    double ss = 0;
    for (float x : v) ss += (x - d.mean) * (x - d.mean);
    d.sd = std::sqrt(ss / double(v.size()));
    return d;
}

double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<float> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

double fractionWithin(const std::vector<float>& v, double t) {
    return v.empty() ? 0.0 : double(std::count_if(v.begin(), v.end(), [t](float x) { return x <= t; })) / double(v.size());
}

std::pair<double, double> robustSpread(const std::vector<float>& v) {
    double med = percentile(v, 0.5);
    std::vector<float> dev;
    for (float x : v) dev.push_back(std::abs(x - float(med)));
    return {med, 1.4826 * percentile(dev, 0.5)};
}

std::vector<std::pair<double, double>> cumulativePercent(const std::vector<float>& v, double step, double max) {
    std::vector<std::pair<double, double>> rows;
    std::vector<float> s(v);
    std::sort(s.begin(), s.end());
    for (double x = 0; x <= max + 1e-9; x += step) {
        double frac = s.empty() ? 0 : double(std::upper_bound(s.begin(), s.end(), float(x)) - s.begin()) / double(s.size());
        rows.emplace_back(x, 100.0 * frac);
    }
    return rows;
}

}  // namespace heft::eval
