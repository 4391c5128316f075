#include "core/teach/snapshot.h"

namespace heft {

const char* featureLabelName(FeatureLabel l) {
    switch (l) {
        case FeatureLabel::Arm: return "arm";
        case FeatureLabel::Object: return "object";
        case FeatureLabel::Background: return "background";
    }
    return "?";
}

FeatureLabel labelWith(const SnapshotFeature& f, bool motionFilter) {
    if (f.operatorSet) return f.label;
    if (!f.inWorkspace) return FeatureLabel::Background;
    if (f.armMatch || f.armShape || f.refinedAway) return FeatureLabel::Arm;
    if (motionFilter && !f.pathKept) return FeatureLabel::Background;
    return FeatureLabel::Object;
}

size_t Snapshot::count(FeatureLabel l) const {
    size_t n = 0;
    for (const auto& f : features) n += f.label == l;
    return n;
}

}  // namespace heft
