#include "core/teach/snapshot.h"

#include <cstdio>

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

std::string labelReason(const SnapshotFeature& f) {
    char buf[160];
    auto path = [&] {
        if (std::isnan(f.pathDistance_m)) return std::string("its path was not compared");
        std::snprintf(buf, sizeof buf, "its path is %.1f cm from %s over %d frames", 100 * f.pathDistance_m,
                      f.pathByGripper ? "the gripper's reported path" : "the arm's", int(f.pathFrames));
        return std::string(buf);
    };
    std::string name = featureLabelName(f.label);
    if (f.operatorSet) return name + ": set by the operator";
    if (!f.inWorkspace) return name + ": outside the arm's workspace";
    if (f.label == FeatureLabel::Arm) {
        if (f.refinedAway) return name + ": cross-object refinement found it on another object too";
        if (f.armMatch) {
            std::snprintf(buf, sizeof buf, "%s: matches the arm database (ratio %.2f)", name.c_str(), f.armRatio);
            return buf;
        }
        if (f.armShape) return name + ": where arm training saw the arm at this pose";
        return name + ": its trajectory mostly matches the arm database";
    }
    if (f.label == FeatureLabel::Background) return name + ": " + path() + ", beyond the motion filter's threshold";
    std::string r = name + ": moves with the arm; " + path();
    if (!std::isnan(f.armRatio)) {
        std::snprintf(buf, sizeof buf, "; no arm match (ratio %.2f)", f.armRatio);
        r += buf;
    }
    return r;
}

size_t Snapshot::count(FeatureLabel l) const {
    size_t n = 0;
    for (const auto& f : features) n += f.label == l;
    return n;
}

}  // namespace heft
