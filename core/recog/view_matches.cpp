#include "core/recog/view_matches.h"

#include <algorithm>
#include <map>

namespace heft {

std::vector<Correspondence> viewMatches(const std::vector<Correspondence>& all,
                                        std::span<const int64_t> snapshotOf, int rank, int64_t* view) {
    std::map<int64_t, int> counts;
    for (const auto& c : all) ++counts[snapshotOf[size_t(c.row)]];
    std::vector<std::pair<int, int64_t>> order;
    for (auto [v, c] : counts) order.emplace_back(c, v);
    std::sort(order.begin(), order.end(), [](auto a, auto b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
    std::vector<Correspondence> out;
    if (size_t(rank) >= order.size()) return out;
    *view = order[size_t(rank)].second;
    for (const auto& c : all)
        if (snapshotOf[size_t(c.row)] == *view) out.push_back(c);
    return out;
}

}  // namespace heft
