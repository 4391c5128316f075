#pragma once
// Paper 2's pipeline on one capture of the two sensors: the table-top objects cut out of the
// depth cloud (table_top.h), each cluster projected into the high-resolution camera as a mask
// (object_mask.h) and described by its local features (rgbd_features.h), with its 3D position
// from the cloud (the paper's R2). What learning and recognition both start from.
#include "core/rgbd/object_mask.h"
#include "core/rgbd/rgbd_features.h"
#include "core/rgbd/table_top.h"

#include <string>
#include <vector>

namespace heft {

struct RgbdFrame {
    Cloud cloud;                      // the depth sensor's cloud (its frame)
    cv::Mat image;                    // the high-resolution camera's BGR image
    Eigen::Isometry3d imageFromCloud = Eigen::Isometry3d::Identity();  // calibrated extrinsics
    CameraIntrinsics2 camera;         // the high-resolution camera
    double depthFocal_px = 525;       // the depth sensor's focal length (for the mask's fill)
};

struct RgbdSegment {
    Extraction::Cluster cluster;      // its id, points and 3D centroid (depth sensor frame, metres)
    ProjectedMask mask;
    cv::Point2f centre;               // the Radial scheme's origin (objectCentreInImage)
    ObjectView view;
    std::string problem;              // why it has no view (empty mask, no features), or empty
};

struct RgbdSegmentation {
    Extraction extraction;
    std::vector<RgbdSegment> segments;
    double extract_ms = 0, mask_ms = 0, features_ms = 0;
};

// Throws heft::Error when the cloud has no plane. A cluster that gives no usable view keeps its
// reason in `problem` (the others are still described).
RgbdSegmentation segmentObjects(const RgbdFrame& frame, const ExtractParams& extract, const RgbdFeatureParams& features);
// The same in two steps, for describing one capture with several feature settings: the clusters
// and their masks and centres, then (again and again) their views.
RgbdSegmentation maskObjects(const RgbdFrame& frame, const ExtractParams& extract);
void describeObjects(const RgbdFrame& frame, RgbdSegmentation& segmentation, const RgbdFeatureParams& features);
// The largest segment with a view (the object of a training scene); -1 when there is none.
int largestSegment(const RgbdSegmentation& s);

}  // namespace heft
