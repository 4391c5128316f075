#pragma once
// Parameters of recognition (see recognizer.h), apart so the settings registry needs no more.
#include "core/params.h"

#include <string>

namespace heft {

#define HEFT_RECOG_PARAMS(X)                                                                                   \
    X(double, ratio, 0.8, aboveUpTo(0, 1), "1", "Lowe's ratio: nearest / nearest-of-another-object distance below this matches") \
    X(double, max_distance, 0.0, inRange(0, 1024), "SIFT units",                                                            \
      "A match is also this close (the tracker's threshold: the same point seen again; 0: the ratio alone, as the paper) [bound: SIFT descriptors of norm 512 lie at most 725 apart]") \
    X(std::string, second_nearest, "object", oneOf("object|point"), "",                                                             \
      "Lowe's second nearest: of another object (object) or of another physical point (point, stricter)")   \
    X(int, ratio_rank, 1, inRange(1, 8), "rank",                                                                                 \
      "The ratio's denominator: the nearest of the rank-th other object (1: Lowe's; 2 lets one look-alike in a large library pass) [bound: recog.neighbours must reach that many objects]") \
    X(std::string, size_check, "match", oneOf("candidates|match|off"), "",                                                            \
      "Stereo: a database feature whose physical size (feature_size.h) differs from the scene feature's by more than " \
      "recog.size_tolerance is no candidate (candidates), or the match is refused (match), or sizes are ignored (off)") \
    X(double, size_tolerance, 1.3, aboveUpTo(1, 1000), "factor", "Physical sizes of a scene feature and its match agree within this factor [bound: beyond, sizes say nothing]") \
    X(bool, arm_negatives, true, noLimit(), "",                                                                        \
      "The arm database's features compete as neighbours: a scene feature nearest the arm is no object's") \
    X(bool, object_frame, true, noLimit(), "",                                                                         \
      "Rigid check: an object's snapshots in one frame (the held object's, by the gripper pose each snapshot recorded, refined by the points they share; else aligned by the points they share), not one at a time") \
    X(bool, top_down, true, noLimit(), "",                                                                             \
      "Lowe's top-down matching: with a pose accepted, scene features that lie where one of the object's points " \
      "falls (recog.ransac_m, or recog.ransac_px for an image) and look like it (recog.top_down_distance) are the object's too") \
    X(double, top_down_distance, 400.0, aboveUpTo(0, 1024), "SIFT units",                                                        \
      "Top-down matching: descriptor distance to the point the pose puts there (the gate stereo.improved_descriptor_threshold " \
      "uses where geometry guards the match) [bound: SIFT descriptors of norm 512 lie at most 725 apart]")                                                              \
    X(bool, pose_veto, false, noLimit(), "",                                                                           \
      "A ratio-test match to a detected object that its pose contradicts (outside the object as placed: the box of its " \
      "learned points widened by recog.ransac_m, or an image's outline) is not the object's (off: a model from few " \
      "snapshots fills less than its object, and Figure 8 loses right matches at 4 and 6 snapshots)") \
    X(int, min_matches, 3, inRange(3, 100000), "count", "Matches an object needs before its geometry is checked (Lowe: three) [bound: more matches than a scene gives]")    \
    X(int, min_inliers, 3, inRange(3, 100000), "count",                                                                         \
      "Inliers of the rigid 3D check an object needs to be detected (three fix a pose; each match has passed the size check) [bound: more matches than a scene gives]") \
    X(double, fit_ratio, 0.9, aboveUpTo(0, 1), "1",                                                                  \
      "Rigid check: where an object's matches that pass recog.ratio are too few for a detection alone, matches with " \
      "Lowe's ratio below this join its fit; they count as the object's only as inliers (at or below recog.ratio: never)") \
    X(double, fit_distance, 300.0, aboveUpTo(0, 1024), "SIFT units",                                                             \
      "Rigid check with the looser matches of recog.fit_ratio: a looser match is also this close to its nearest, " \
      "the same point seen again by the tracker's measure (tracker.descriptor_threshold) [bound: SIFT descriptors of norm 512 lie at most 725 apart]")                          \
    X(int, min_ratio_inliers, 2, inRange(2, 100000), "count",                                                                    \
      "Rigid check with the looser matches of recog.fit_ratio: inliers that pass recog.fit_anchor_ratio the detection still needs " \
      "(two fix all but the turn about the line through them; the looser ones fix that turn) [bound: more matches than a scene gives]")                      \
    X(double, fit_anchor_ratio, 0.7, aboveUpTo(0, 1), "1",                                                              \
      "Rigid check with the looser matches of recog.fit_ratio: Lowe's ratio of the sure inliers it rests on, stricter than " \
      "recog.ratio as the looser ones are less sure (Lowe 2004, fig. 11: far fewer false matches below 0.7)")     \
    X(int, min_looser_support, 5, inRange(3, 100000), "count",                                                                  \
      "Rigid check with the looser matches of recog.fit_ratio: scene features that agree with its pose (inliers and " \
      "top-down matches, recog.top_down_distance) the detection needs, more than a sure one's recog.min_inliers [bound: more matches than a scene gives]")   \
    X(int, min_instance_inliers, 5, inRange(3, 100000), "count",                                                                \
      "Rigid 3D check: inliers a further instance of a detected object needs (recog.max_instances); its matches are what " \
      "the first pose left, the clutter's among them, and three of six such fit a rigid transform by chance [bound: more matches than a scene gives]")       \
    X(int, min_homography_inliers, 5, inRange(5, 100000), "count", "Inliers of the homography check (four fit any homography) [bound: more matches than a scene gives]")  \
    X(double, ransac_px, 3.0, aboveUpTo(0, 1000), "px", "Homography check: reprojection error of an inlier, at the scene's working resolution (sift.max_image_side) [bound: larger than the working image]") \
    X(double, model_px, 1.0, aboveUpTo(0, 1000), "px", "Homography check: the model is fitted to the matches within this error (working resolution) [bound: larger than the working image]") \
    X(bool, one_to_one, true, noLimit(), "",                                                                           \
      "Geometric checks count each scene location and each model location once (SIFT repeats a keypoint per orientation)") \
    X(double, max_log_nfa, 0.0, inRange(-300, 300), "log10",                                                                     \
      "Every geometric check (homography: verification.h; rigid 3D: rigid_chance.h; layout: layout.h) is accepted when " \
      "its number of false alarms (how many detections this good chance alone would give) is at most 10^this (0: one, ORSA's choice) [bound: 10^this must be a double]")                                  \
    X(double, scale_tolerance, 2.0, inRange(1, 1000), "factor",                                                               \
      "Homography check: an inlier's SIFT scale ratio (scene / model) agrees with the homography's local scale within this [bound: beyond, scales say nothing]") \
    X(double, max_anisotropy, 4.0, inRange(1, 1000), "factor",                                                                 \
      "Homography check: the view may be stretched this much more one way than the other (a flat object at 75 deg: 3.9) [bound: beyond, the check says nothing]") \
    X(double, max_perspective, 4.0, inRange(1, 1000), "factor",                                                                \
      "Homography check: the largest over the smallest local scale at the view's corners [bound: beyond, the check says nothing]")                   \
    X(double, max_scale, 16.0, aboveUpTo(1, 1000), "factor", "Homography check: the view appears at 1/this .. this times its learned size [bound: beyond, the check says nothing]") \
    X(double, min_outline_px, 24.0, inRange(0, 16384), "px", "Homography check: the outline's square root of area at the scene's working resolution [bound: the largest image]") \
    X(double, min_inside, 0.4, inRange(0, 1), "1", "Homography check: fraction of the outline's area inside the scene image") \
    X(double, max_overlap, 0.5, aboveUpTo(0, 1), "1",                                                                         \
      "Two detections whose outlines share more than this fraction of the smaller claim one region: the weaker is rejected") \
    X(int, second_look_votes, 0, inRange(0, 100000), "count",                                                         \
      "Image path: an object with at least this many ratio-test matches and no detection gets a second look, in which a " \
      "scene feature whose nearest in the database is the object's also matches it when it passes Lowe's test within that " \
      "learned view (recog.ratio): in a large library a look-alike of another object (a tile of the same painting, a sibling " \
      "product) fails the ratio test of features that are the object's own (0: off; docs/results.md measures 2)")        \
    X(bool, layout, true, noLimit(), "",                                                                              \
      "Image path: a region of the photo no feature detection explains (a convex quadrilateral: a frame, a panel) is " \
      "compared with the learned images' global layouts (layout.h: a plain canvas has too few distinctive SIFT features); " \
      "accepted by the number of false alarms that unrelated learned images give (recog.max_log_nfa)") \
    X(double, layout_min_area, 0.02, aboveUpTo(0, 1), "1", "Layout regions: the smallest quadrilateral, as a fraction of the image's area") \
    X(double, layout_max_corner_deg, 25.0, inRange(0, 45), "deg",                                                   \
      "Layout regions: a corner's deviation from a right angle (a rectangle seen within about 40 deg of frontal)") \
    X(double, layout_aspect_tolerance, 1.25, inRange(1, 1000), "factor",                                                   \
      "Layout regions: the region's width over height and the learned image's agree within this factor [bound: beyond, the check says nothing]")      \
    X(int, max_instances, 8, inRange(1, 1000), "count", "Instances of one object searched for in one image or stereo frame (each with its own outline or pose) [bound: each instance is one more search over what the others left: time]") \
    X(double, ransac_m, 0.02, aboveUpTo(0, 10), "m",                                                                          \
      "Rigid 3D check: distance of an inlier after the transform (3 sd of stereo depth at 0.7 m: 0.5 px of disparity is 4 mm) [bound: larger than any workspace]") \
    X(int, ransac_iterations, 2000, inRange(1, 1000000), "count", "RANSAC iterations of the rigid 3D check [bound: a million take about a second per object]")                       \
    X(double, pose_depth_noise, 6.0, inRange(1, 1000), "factor",                                                              \
      "Stereo pose: a point's noise along its viewing ray over that across it, for the pose's refit (depth / baseline: 0.7 m / 0.12 m; 1: plain least squares) [bound: beyond, depth is ignored anyway]") \
    X(std::string, index, "hnsw", oneOf("hnsw|flann"), "",                                                             \
      "Nearest-neighbour search over a database of 4000 features or more (fewer: exact): hnsw (hnswlib's graph over SIFT's bytes) or flann (OpenCV's randomised KD-trees over floats); docs/results.md compares them") \
    X(int, hnsw_m, 16, inRange(4, 64), "links", "hnsw: links per node and layer [bound: memory grows with it]")                                            \
    X(int, hnsw_ef_construction, 100, inRange(8, 2000), "count", "hnsw: candidates kept while building the graph [bound: build time grows with it]")      \
    X(int, hnsw_ef, 64, inRange(8, 100000), "count", "hnsw: candidates kept while searching, at least recog.neighbours are [bound: time per query grows with it]") \
    X(int, kd_trees, 4, inRange(1, 16), "count", "FLANN randomised KD-trees over the database [bound: each tree indexes the whole database: memory]")                              \
    X(int, checks, 256, inRange(1, 1000000), "count", "FLANN leaves searched per query [bound: time per query grows with it]")                                         \
    X(int, neighbours, 32, inRange(2, 1024), "count", "Neighbours fetched to find the nearest of another object [bound: each query keeps this many results: memory]") \
    X(bool, keep_index, true, noLimit(), "",                                                                           \
      "Keep the prepared features and the search index beside the database (DB.features, DB.hnsw or DB.flann) and reuse them until the database or the " \
      "index parameters change: building them is most of a large database's start-up")

struct RecognitionParams {
    HEFT_RECOG_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "recog.");
    void validate() const;
};

}  // namespace heft
