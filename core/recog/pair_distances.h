#pragma once
// What chance looks like, for the a-contrario tests (rigid_chance.h, layout.h): the distribution
// of distances between unrelated pairs of a set.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace heft {

// The sorted distances of a set's pairs (those `distance` gives one for): every pair of up to
// allPairsUpTo items; beyond, as many pairs as that gives, drawn with a fixed seed (the same set,
// the same distances), at most four draws per pair wanted.
std::vector<float> sortedPairDistances(size_t n, const std::function<std::optional<float>(size_t, size_t)>& distance,
                                       size_t allPairsUpTo, uint32_t seed);

// log10 of the binomial coefficient C(n, k).
double log10Binomial(int n, int k);

}  // namespace heft
