#pragma once
// Snapshots and sessions with known contents, for the object database's tests on either store.
#include "core/db/object_database.h"
#include "core/teach/descriptor.h"
#include "teach_fixtures.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace heft::test {

// A snapshot of n features: SIFT-like integral descriptors, labels cycling arm/object/background
// (arm/background only for an arm-training snapshot).
inline Snapshot makeSnapshot(int number, int n, unsigned seed, bool armTraining = false) {
    Snapshot s;
    s.number = number, s.frame = 5 * number, s.time_s = 0.2 * number, s.imageSize = {640, 480};
    s.descriptors.create(n, kSiftDescriptorSize, CV_32F);
    for (int i = 0; i < n; ++i) {
        cv::Mat d = randomDescriptor(seed * 100 + unsigned(i));
        for (int k = 0; k < d.cols; ++k) s.descriptors.at<float>(i, k) = std::min(255.f, std::round(d.at<float>(k)));
        SnapshotFeature f;
        f.feature.left = cv::KeyPoint(10.f + i, 20.f + i, 3.5f, 45.f + i, 0.02f, 1);
        f.feature.right = f.feature.left;
        f.feature.xRight = f.feature.left.pt.x - 30.f;
        f.feature.right.pt.x = f.feature.xRight;
        f.feature.position_m = Eigen::Vector3d(0.01 * i, -0.02, 0.7 + 0.001 * i);
        f.trajectoryId = 1000 + i;
        f.label = FeatureLabel(i % 3);
        if (armTraining && f.label == FeatureLabel::Object) f.label = FeatureLabel::Background;
        f.armRatio = 0.5f + 0.01f * float(i), f.armMatch = i % 2, f.pathKept = i % 4 != 0;
        f.pathDistance_m = 0.001f * float(i), f.pathFrames = int16_t(i), f.trajectoryVotes = int16_t(2 * i);
        s.features.push_back(f);
    }
    if (!armTraining)  // a small image, so that round trips carry images too
        cv::imencode(".jpg", cv::Mat(24, 32, CV_8UC3, cv::Scalar(seed % 255, 80, 160)), s.imageJpeg);
    return s;
}

inline void fillTaught(db::ObjectDatabase& db, const std::string& object, int snapshots, int features) {
    int64_t s = db.beginSession(SessionKind::ObjectTeaching, object, "test", "{}");
    for (int k = 0; k < snapshots; ++k) db.addSnapshot(s, makeSnapshot(k, features, unsigned(k + 7)));
    db.endSession(s, 10 * snapshots, 4.5, db::ObjectDatabase::OtherSessions::Replace);
}

}  // namespace heft::test
