#pragma once
// How the object database's rows hold what Heft keeps in memory: a snapshot's pose columns, a
// feature's flags, descriptors (bytes when they are whole numbers), PNG images, label classes.
// Shared by the database's implementation files; not part of its interface.
#include "core/db/records.h"
#include "core/teach/snapshot.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace heft::db::rows {

// A snapshot pose's seven columns from `first` on: x, y, z (m), then the unit quaternion w, x, y, z.
template <class Row>
Eigen::Isometry3d poseFrom(const Row& s, int first) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Quaterniond q(s.real(first + 3), s.real(first + 4), s.real(first + 5), s.real(first + 6));
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(s.real(first), s.real(first + 1), s.real(first + 2));
    return T;
}

enum FeatureFlag : int {
    kInWorkspace = 1,
    kArmMatch = 2,
    kArmShape = 4,
    kOnArmTrajectory = 8,
    kPathKept = 16,
    kRefinedAway = 32,
    kOperatorSet = 64,
    kPathByGripper = 128,
};

int flagsOf(const SnapshotFeature& f);
void setFlags(SnapshotFeature& f, int flags);
// OpenCV's SIFT descriptors are whole numbers in [0, 255]: stored as bytes when they are, which
// is lossless and a quarter of the size; anything else is stored as float32.
std::vector<uint8_t> encodeDescriptor(const float* d, int n);
void decodeDescriptor(const void* blob, size_t bytes, int n, float* out);
// Throws heft::Error naming `what` when the image is empty or PNG cannot hold it.
std::vector<uint8_t> png(const cv::Mat& image, const std::string& what);
// A descriptor as stored: descriptor_len values in as many bytes (uint8) or four times as many (float32).
bool descriptorBlobFits(int n, size_t bytes);
// One that does not, named with what it holds and what Heft reads.
[[noreturn]] void throwDescriptorBlob(const std::string& where, int n, size_t bytes);
cv::Mat unpng(const void* data, size_t bytes, int flags);
std::string classesJson(const std::map<int, LabelClass>& classes);
std::map<int, LabelClass> classesFromJson(const std::string& text);

}  // namespace heft::db::rows
