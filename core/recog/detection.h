#pragma once
// What recognition looks at (one frame's features) and what it finds (detections, each with the
// evidence it rests on, and the candidates rejected with the reason): the types every stage of
// the recogniser passes on (core/recog/recognizer.h runs them).
#include "core/recog/layout.h"

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace heft {

// What recognition looks at: features of one test frame.
struct SceneFeatures {
    std::vector<cv::Point2f> points;           // left image
    std::vector<Eigen::Vector3f> positions_m;  // left camera frame; empty for a single image
    std::vector<float> sizes_m;                // stereo: each feature's physical size (see feature_size.h); may be empty
    std::vector<float> sizes_px;               // each keypoint's diameter in original pixels; may be empty
    cv::Mat descriptors;                       // CV_32F x 128
    cv::Size imageSize;
    double pixelScale = 1;  // original pixels per pixel of the working resolution SIFT ran at
    std::vector<LayoutRegion> regions;  // a photo's candidate regions for the layout check (layout.h); may be empty
};

struct Detection {
    std::string object;
    int objectIndex = -1;
    int matches = 0;        // scene features matched to this object (all views)
    int viewMatches = 0;    // of them, to the view the check used
    int inliers = 0;        // one per scene location and model location (verification.h)
    double logNfa = NAN;    // log10 of the number of false alarms of the inliers (image: verification.h, stereo: rigid_chance.h)
    int64_t view = 0;       // the learned snapshot the geometry was fitted to (with recog.object_frame,
                            // its object's reference snapshot, whose frame the aligned ones share)
    std::string rejectedBecause;  // empty when detected
    std::string rejectedBy;       // the stage that rejected it (acceptance/acceptance_test.h), empty when detected
    // What the detection rests on: "features" (matched features and their geometry) or "layout"
    // (image path: a region's global layout, layout.h; no inliers, the outline is the region's).
    std::string evidence = "features";
    double layoutDistance = NAN;  // layout: the region's distance to the learned image's layout
    // Stereo: transform from the view's camera frame to the scene's; position = the centroid of
    // the inlier scene points (where a grasp would go).
    std::optional<Eigen::Isometry3d> pose;
    std::optional<Eigen::Vector3d> position_m;
    cv::Mat homography;                // image: view -> scene (3x3 CV_64F)
    std::vector<cv::Point2f> corners;  // image: the view's corners in the scene
    int topDownMatches = 0;            // scene features added by top-down matching (recog.top_down)
    std::vector<int> inlierFeatures;   // scene feature indices
    std::vector<cv::Point2f> inlierViewPoints;  // the view's keypoints they matched (same order)
};

struct Recognition {
    std::vector<Detection> detections;  // best first; an object shown twice is two detections
    std::vector<Detection> rejected;    // each candidate object's first failed check, and detections lost to arbitration
    std::vector<int> matchedObject;     // per scene feature: object index of its Lowe match, -1 none
    std::vector<int> confirmedObject;   // per scene feature: object of a detection it is an inlier of, -1 none
    // Per scene feature: the recognizer's answer, -1 none. The inliers of accepted detections and
    // the features top-down matching finds where their poses put the objects' points first (the
    // best detection first), then the ratio test's matches.
    std::vector<int> recognizedObject;
    // Per scene feature, whatever the tests decided: the nearest object feature (row of
    // Recognizer::features(), -1 when the nearest was the arm's or none), its distance (SIFT
    // units) and Lowe's ratio against the nearest of another object (or point).
    std::vector<int> nearestRow;
    std::vector<float> nearestDistance, nearestRatio;
    double match_ms = 0, geometry_ms = 0;
};

}  // namespace heft
