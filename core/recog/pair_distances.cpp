#include "core/recog/pair_distances.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace heft {

std::vector<float> sortedPairDistances(size_t n, const std::function<std::optional<float>(size_t, size_t)>& distance,
                                       size_t allPairsUpTo, uint32_t seed) {
    std::vector<float> out;
    if (n < 2) return out;
    if (n <= allPairsUpTo) {
        out.reserve(n * (n - 1) / 2);
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j)
                if (auto d = distance(i, j)) out.push_back(*d);
    } else {
        const size_t wanted = allPairsUpTo * (allPairsUpTo - 1) / 2;
        out.reserve(wanted);
        std::mt19937 rng(seed);
        std::uniform_int_distribution<size_t> pick(0, n - 1);
        for (size_t draws = 0; out.size() < wanted && draws < 4 * wanted;) {
            const size_t i = pick(rng), j = pick(rng);
            if (i == j) continue;
            ++draws;
            if (auto d = distance(i, j)) out.push_back(*d);
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

double log10Binomial(int n, int k) {
    return (std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0)) / std::log(10.0);
}

}  // namespace heft
