#include "core/teach/refiner.h"

#include "core/error.h"
#include "core/teach/descriptor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>

namespace heft {

void RefineParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_REFINE_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void RefineParams::validate() const {
    const std::string prefix = "refine.";
    HEFT_REFINE_PARAMS(HEFT_PARAM_CHECK)
}

namespace {

// The object features of a snapshot: their rows.
std::vector<int> objectRows(const Snapshot& s) {
    std::vector<int> rows;
    for (int i = 0; i < int(s.features.size()); ++i)
        if (s.features[size_t(i)].label == FeatureLabel::Object) rows.push_back(i);
    return rows;
}

// True when descriptor q's nearest among rows of b is closer than ratio x the second nearest.
bool ratioMatch(const float* q, const Snapshot& b, const std::vector<int>& rows, double ratio, double maxDistance) {
    float d1 = std::numeric_limits<float>::infinity(), d2 = d1;
    for (int r : rows) {
        float d = descriptorDistanceSq(q, b.descriptors.ptr<float>(r));
        if (d < d1) d2 = d1, d1 = d;
        else if (d < d2) d2 = d;
    }
    if (rows.size() < 2 || !(std::sqrt(d1) < ratio * std::sqrt(d2))) return false;
    return maxDistance <= 0 || std::sqrt(d1) <= maxDistance;
}

}  // namespace

RefineReport refineAcrossObjects(std::vector<TaughtObject>& objects, const RefineParams& params) {
    params.validate();
    RefineReport report;
    // Every snapshot of every object, with its object features (before refinement).
    struct Ref {
        int object;
        const Snapshot* snapshot;
        std::vector<int> rows;
    };
    std::vector<Ref> all;
    for (int o = 0; o < int(objects.size()); ++o)
        for (const auto& s : objects[size_t(o)].snapshots) all.push_back({o, &s, objectRows(s)});
    std::mt19937 rng(unsigned(params.seed));
    // marks[o][snapshot][feature]: the other objects it matched.
    std::vector<std::vector<std::vector<std::set<int>>>> marks(objects.size());
    for (int o = 0; o < int(objects.size()); ++o) {
        std::vector<const Ref*> others;
        for (const auto& r : all)
            if (r.object != o) others.push_back(&r);
        auto& objMarks = marks[size_t(o)];
        objMarks.resize(objects[size_t(o)].snapshots.size());
        for (size_t si = 0; si < objects[size_t(o)].snapshots.size(); ++si) {
            const Snapshot& a = objects[size_t(o)].snapshots[si];
            objMarks[si].resize(a.features.size());
            std::vector<const Ref*> sample = others;
            if (params.sampled_snapshots > 0 && int(sample.size()) > params.sampled_snapshots) {
                std::shuffle(sample.begin(), sample.end(), rng);
                sample.resize(size_t(params.sampled_snapshots));
            }
            std::vector<int> aRows = objectRows(a);
            for (const Ref* b : sample) {
                ++report.compared;
                for (int r : aRows)
                    if (ratioMatch(a.descriptors.ptr<float>(r), *b->snapshot, b->rows, params.ratio, params.max_distance))
                        objMarks[si][size_t(r)].insert(b->object);
            }
        }
    }
    for (size_t o = 0; o < objects.size(); ++o)
        for (size_t si = 0; si < objects[o].snapshots.size(); ++si) {
            Snapshot& s = objects[o].snapshots[si];
            for (size_t f = 0; f < s.features.size(); ++f)
                if (int(marks[o][si][f].size()) >= params.min_objects) {
                    s.features[f].refinedAway = true;
                    s.features[f].label = FeatureLabel::Arm;
                    ++report.marked;
                }
        }
    return report;
}

}  // namespace heft
