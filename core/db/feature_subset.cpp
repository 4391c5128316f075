#include "core/db/feature_subset.h"

namespace heft::db {

ObjectFeatureSet withoutObjects(const ObjectFeatureSet& set, const std::set<std::string>& leaveOut) {
    ObjectFeatureSet out;
    std::vector<int> newIndex(set.objectNames.size(), -1);
    for (size_t i = 0; i < set.objectNames.size(); ++i)
        if (!leaveOut.count(set.objectNames[i])) newIndex[i] = int(out.objectNames.size()), out.objectNames.push_back(set.objectNames[i]);
    std::vector<int> rows;
    for (size_t r = 0; r < set.objectOf.size(); ++r)
        if (newIndex[size_t(set.objectOf[r])] >= 0) rows.push_back(int(r));
    out.descriptors.create(int(rows.size()), set.descriptors.cols, set.descriptors.type());
    std::set<int64_t> snapshots;
    for (size_t k = 0; k < rows.size(); ++k) {
        const size_t r = size_t(rows[k]);
        set.descriptors.row(int(r)).copyTo(out.descriptors.row(int(k)));
        out.objectOf.push_back(newIndex[size_t(set.objectOf[r])]);
        out.snapshotOf.push_back(set.snapshotOf[r]);
        out.pointOf.push_back(set.pointOf[r]);
        out.keypoints.push_back(set.keypoints[r]);
        if (r < set.sizes_px.size()) out.sizes_px.push_back(set.sizes_px[r]);
        out.positions_m.push_back(set.positions_m[r]);
        if (r < set.imageSizeOf.size()) out.imageSizeOf.push_back(set.imageSizeOf[r]);
        snapshots.insert(set.snapshotOf[r]);
    }
    out.negatives = set.negatives;
    auto keep = [&](const auto& from, auto& to) {
        for (const auto& [snapshot, value] : from)
            if (snapshots.count(snapshot)) to.emplace(snapshot, value);
    };
    keep(set.cameraFromGripperOf, out.cameraFromGripperOf);
    keep(set.graspOf, out.graspOf);
    keep(set.pictureOf, out.pictureOf);
    return out;
}

}  // namespace heft::db
