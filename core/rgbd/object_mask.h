#pragma once
// A cluster of the depth sensor's cloud as a mask in the high-resolution camera (paper 2, III-A):
// its points projected with the calibrated extrinsics and the camera's intrinsics. The projected
// points are much sparser than the camera's pixels (the camera has ~2.7x the depth sensor's
// resolution and the cloud is voxelised), so the mask is filled: each point is drawn as a disc as
// large as the gap between neighbouring points, then a morphological closing fills what is left,
// and holes inside the outline are filled. No convex hull: it would swallow background between
// the arms of a concave object.
#include "core/rgbd/table_top.h"

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <array>
#include <string>

namespace heft {

struct CameraIntrinsics2 {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    cv::Size size;
};

struct ProjectedMask {
    cv::Mat mask;            // CV_8UC1, 255 inside
    int projectedPoints = 0; // cluster points that fell inside the image
    int discRadius_px = 0, closing_px = 0;
    cv::Rect box;            // the mask's bounding box
    std::string how() const;
};

// Throws heft::Error when no point of the cluster projects into the image (the mask would be empty).
ProjectedMask projectClusterMask(const Cloud& cloud, const std::vector<uint32_t>& labels, uint32_t cluster,
                                 const Eigen::Isometry3d& cameraFromCloud, const CameraIntrinsics2& camera,
                                 double depthFocal_px);

// Where the object's vertical axis meets the image: the centre of its top (the cluster's points
// within 1 cm of its top height above the table plane), projected. The top height is a high
// percentile, not the highest point: a few stray depth points above the object (mixed pixels
// at its edge) would otherwise stand for its top and drag the centre away. Unlike the mask's centroid
// it does not move with the side faces perspective shows, nor with a turn about that axis; the
// Radial scheme orients keypoints away from it. Falls back to the mask's centroid.
cv::Point2f objectCentreInImage(const Cloud& cloud, const std::vector<uint32_t>& labels, uint32_t cluster,
                                const std::array<double, 4>& plane, const Eigen::Isometry3d& cameraFromCloud,
                                const CameraIntrinsics2& camera, const cv::Mat& mask);

}  // namespace heft
