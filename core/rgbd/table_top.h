#pragma once
// Table-top object extraction (paper 2): voxel grid, RANSAC plane fit and removal of its inliers,
// Euclidean clustering (or LCCP: supervoxels and locally convex connected patches, for stacked and
// touching objects). PCL does the work; this header keeps PCL out of its users.
#include "core/rgbd/extract_params.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace heft {

// A point cloud as read from a file: organised (width x height) or not; NaN points kept.
struct Cloud {
    int width = 0, height = 1;
    std::vector<Eigen::Vector3f> xyz;
    std::vector<std::array<uint8_t, 3>> rgb;  // empty when the file has none
    std::vector<uint32_t> labels;             // the file's `label` field, empty when absent
    size_t validPoints() const;
};

// PCL's reader (ASCII, binary, binary_compressed), behind Heft's header check (pcd_header.h).
// Throws heft::Error naming the file when it does not load (truncated, not PCD, a header PCL would
// misread), has no x/y/z fields, or has no finite point.
Cloud loadPcd(const std::string& path);
// Writes the cloud with a per-point `label` field (binary_compressed).
void savePcdWithLabels(const Cloud& cloud, const std::vector<uint32_t>& labels, const std::string& path);

struct Extraction {
    std::array<double, 4> plane{};  // a x + b y + c z + d = 0, unit normal
    size_t planeInliers = 0;        // of the voxel-filtered cloud
    struct Cluster {
        int id = 0;                 // its label: 2, 3, ...
        size_t points = 0;          // input points
        Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    };
    std::vector<Cluster> clusters;
    std::vector<uint32_t> labels;   // per input point: 0 none, 1 plane, 2.. cluster
    double ms = 0;
};

// Throws heft::Error when no plane is found.
Extraction extractTableTop(const Cloud& cloud, const ExtractParams& params);

// The mOSD score of a segmentation against the file's labels (0 invalid, 1-9 table, 20.. objects:
// each distinct label >= 20 is one ground-truth segment, as the modified OSD gives disjoint parts
// labels of their own; `merged` also scores whole objects, label / 10).
struct SegmentationScore {
    int objects = 0, segments = 0;
    double recall50 = 0, precision50 = 0, meanBestIou = 0;
};
SegmentationScore scoreSegmentation(const std::vector<uint32_t>& truth, const std::vector<uint32_t>& predicted,
                                    bool merged);

}  // namespace heft
