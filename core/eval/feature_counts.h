#pragma once
// The paper's Tables 1-3 counts: snapshot features scored by the ground-truth surface at their
// left keypoint. Labelled object: true on the held object, false anywhere else (arm, gripper,
// marker, background, distractor). Labelled arm: false on the held object, true anywhere else.
// Features the filters dropped (labelled background) are not counted.
#include "core/ground_truth.h"
#include "core/teach/snapshot.h"

#include <functional>
#include <vector>

namespace heft::eval {

struct FeatureCounts {
    double true_arm = 0, true_object = 0, false_arm = 0, false_object = 0;
    // False object features by the surface they lie on.
    double false_object_on_arm = 0, false_object_on_marker = 0, false_object_on_distractor = 0,
           false_object_on_background = 0;
    void add(const FeatureCounts& o);
    FeatureCounts scaled(double k) const;
    double objectPrecision() const;
    double armPrecision() const;
};

using Labeller = std::function<FeatureLabel(const SnapshotFeature&)>;

// truth[i]: the surface class under snapshot feature i.
FeatureCounts countFeatures(const Snapshot& s, const std::vector<SurfaceClass>& truth, const Labeller& label);

}  // namespace heft::eval
