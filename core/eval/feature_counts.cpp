#include "core/eval/feature_counts.h"

namespace heft::eval {

void FeatureCounts::add(const FeatureCounts& o) {
    true_arm += o.true_arm, true_object += o.true_object, false_arm += o.false_arm, false_object += o.false_object;
    false_object_on_arm += o.false_object_on_arm, false_object_on_marker += o.false_object_on_marker;
    false_object_on_distractor += o.false_object_on_distractor;
    false_object_on_background += o.false_object_on_background;
}

FeatureCounts FeatureCounts::scaled(double k) const {
    FeatureCounts c = *this;
    c.true_arm *= k, c.true_object *= k, c.false_arm *= k, c.false_object *= k;
    c.false_object_on_arm *= k, c.false_object_on_marker *= k, c.false_object_on_distractor *= k;
    c.false_object_on_background *= k;
    return c;
}

double FeatureCounts::objectPrecision() const {
    return true_object + false_object > 0 ? true_object / (true_object + false_object) : 0.0;
}

double FeatureCounts::armPrecision() const {
    return true_arm + false_arm > 0 ? true_arm / (true_arm + false_arm) : 0.0;
}

FeatureCounts countFeatures(const Snapshot& s, const std::vector<SurfaceClass>& truth, const Labeller& label) {
    FeatureCounts c;
    for (size_t i = 0; i < s.features.size() && i < truth.size(); ++i) {
        FeatureLabel l = label(s.features[i]);
        bool onObject = truth[i] == SurfaceClass::HeldObject;
        if (l == FeatureLabel::Arm) (onObject ? c.false_arm : c.true_arm) += 1;
        if (l != FeatureLabel::Object) continue;
        if (onObject) {
            c.true_object += 1;
            continue;
        }
        c.false_object += 1;
        switch (truth[i]) {
            case SurfaceClass::Arm:
            case SurfaceClass::Gripper: c.false_object_on_arm += 1; break;
            case SurfaceClass::Marker: c.false_object_on_marker += 1; break;
            case SurfaceClass::Distractor: c.false_object_on_distractor += 1; break;
            default: c.false_object_on_background += 1; break;
        }
    }
    return c;
}

}  // namespace heft::eval
