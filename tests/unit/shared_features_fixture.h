#pragma once
// A database of objects taught with some features in common (the same sticker on each, say):
// what cross-object refinement moves to the arm. For the refinement tests of the core and the window.
#include "core/db/object_database.h"
#include "teach_fixtures.h"

#include <string>
#include <vector>

namespace heft::test {

// One snapshot: `own` features of its own, then one near each of the `shared` descriptors.
inline Snapshot snapshotWithShared(unsigned seed, int own, const std::vector<cv::Mat>& shared) {
    Snapshot s;
    s.imageSize = {640, 480};
    s.descriptors.create(own + int(shared.size()), kSiftDescriptorSize, CV_32F);
    for (int i = 0; i < s.descriptors.rows; ++i) {
        cv::Mat d = i < own ? randomDescriptor(seed * 1000 + unsigned(i)) : descriptorAt(shared[size_t(i - own)], 30, seed + unsigned(i));
        for (int k = 0; k < d.cols; ++k) s.descriptors.at<float>(i, k) = std::min(255.f, std::max(0.f, std::round(d.at<float>(k))));
        SnapshotFeature f;
        f.label = FeatureLabel::Object;
        f.feature.position_m = Eigen::Vector3d(0.01 * i, 0, 0.7);
        s.features.push_back(f);
    }
    return s;
}

// Each object one complete session of one snapshot: `own` features its own, `shared` in common.
inline void teachObjectsSharingFeatures(db::ObjectDatabase& db, const std::vector<std::string>& objects, int own, int shared) {
    std::vector<cv::Mat> common;
    for (int i = 0; i < shared; ++i) common.push_back(randomDescriptor(90000 + unsigned(i)));
    unsigned seed = 1;
    for (const auto& name : objects) {
        int64_t s = db.beginSession(SessionKind::ObjectTeaching, name, "test", "{}");
        db.addSnapshot(s, snapshotWithShared(seed++, own, common));
        db.endSession(s, 5, 15, db::ObjectDatabase::OtherSessions::Replace);
    }
}

inline size_t objectLabelled(const db::ObjectDatabase& db, const std::string& name) {
    size_t n = 0;
    const auto object = db.taughtObject(name);
    for (const auto& s : object->snapshots)
        for (const auto& f : s.features) n += f.label == FeatureLabel::Object;
    return n;
}

}  // namespace heft::test
