#pragma once
// The arm feature database (paper 1, section 3.4): the features a training run with an empty
// gripper snapshotted. A snapshot feature is an arm feature when its nearest database feature is
// closer than ratio x the second nearest (Lowe 2004). The FLANN KD-tree is built once, when the
// database is made.
//
// The database holds each arm point many times (once per training snapshot it took part in), so
// the "second nearest" is Lowe's own definition: the nearest feature of a *different* point (here:
// another training trajectory). Otherwise a point's own copies would make every ratio near 1.
#include "core/params.h"

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cv::flann { class Index; }

namespace heft {

struct Snapshot;

#define HEFT_ARM_PARAMS(X)                                                                                  \
    X(double, ratio, 0.8, aboveUpTo(0, 1), "1", "Lowe's ratio: nearest / second-nearest arm-database distance below this is arm") \
    X(int, kd_trees, 4, inRange(1, 16), "count", "FLANN randomised KD-trees of the arm database [bound: each tree indexes the whole database: memory]")                         \
    X(int, checks, 128, inRange(1, 1000000), "count", "FLANN leaves searched per query (more: closer to exact) [bound: time per query grows with it]")             \
    X(int, neighbours, 24, inRange(1, 1024), "count", "Neighbours fetched per query to find the nearest of another point [bound: each query keeps this many results: memory]")  \
    X(double, same_point_distance, 250.0, inRange(0, 1024), "SIFT units",                                                   \
      "Database features this close are copies of one point (the paper's tracking threshold, 100 + 3 x 50) [bound: SIFT descriptors of norm 512 lie at most 725 apart]")     \
    X(double, max_distance, 250.0, inRange(0, 1024), "SIFT units",                                                         \
      "An arm match is also this close (the paper's tracking threshold: the same point seen again; 0: ratio only) [bound: SIFT descriptors of norm 512 lie at most 725 apart]") \
    X(double, shape_radius_m, 0.03, inRange(0, 10), "m",                                                                 \
      "A feature this close to where training saw the arm at the same pose is arm (0: descriptors only, as the paper) [bound: larger than any workspace]")

// What training stored: each arm feature's descriptor, its training trajectory, and where it was
// (left camera frame) at which training snapshot.
struct ArmFeatures {
    cv::Mat descriptors;                        // CV_32F, one row per arm feature
    std::vector<int64_t> groups;                // training trajectory of each row
    std::vector<Eigen::Vector3f> positions_m;   // empty in stores written before positions were kept
    std::vector<int> snapshotOf;                // training snapshot number of each row
    std::string source;                         // where it was trained
    int snapshots = 0;
};

struct ArmParams {
    HEFT_ARM_PARAMS(HEFT_PARAM_FIELD)
    void bind(ParamSet& set, const std::string& prefix = "arm.");
    void validate() const;
};

struct RatioMatch {
    int nearest = -1;
    float nearestDistance = 0, secondDistance = 0;
    float ratio = NAN;  // nearest / second (NaN when the database has fewer than two features)
};

class ArmDatabase {
public:
    // descriptors: CV_32F, 128 columns, one row per arm feature; groups: the physical point
    // (training trajectory) of each row, or empty when every row is its own point. Throws
    // heft::Error when it is empty, of another descriptor size or type.
    ArmDatabase(cv::Mat descriptors, std::vector<int64_t> groups, ArmParams params = {});
    // With the training positions too: enables the arm-shape test.
    ArmDatabase(const ArmFeatures& features, ArmParams params);
    ~ArmDatabase();
    ArmDatabase(const ArmDatabase&) = delete;
    ArmDatabase& operator=(const ArmDatabase&) = delete;

    // Nearest and second nearest of each query row.
    std::vector<RatioMatch> match(const cv::Mat& queries) const;
    // Lowe's ratio test, plus (Heft's addition) an absolute cap: among a thousand arm features
    // some are by chance well ahead of the rest for an object feature; the same arm point seen
    // again is as close as the tracker asks a feature seen again to be.
    bool isArm(const RatioMatch& m) const {
        return m.ratio < params_.ratio && (params_.max_distance <= 0 || m.nearestDistance <= params_.max_distance);
    }

    // The arm-shape test (Heft's addition, for features at the arm's edges whose descriptors
    // take in the held object behind them and so match nothing trained with an empty gripper):
    // training saw the arm at the same pose at the same snapshot of the same motion. The offset
    // between the two runs is the median displacement of this snapshot's arm matches that come
    // from that training snapshot; a feature within shape_radius_m of a training arm feature
    // after the offset lies on the arm. Nothing when the test cannot be made.
    struct ShapeFrame {
        int snapshot = -1;
        Eigen::Vector3f offset_m = Eigen::Vector3f::Zero();
    };
    std::optional<ShapeFrame> alignShape(int snapshot, const std::vector<RatioMatch>& matches,
                                         const std::vector<Eigen::Vector3f>& positions_m) const;
    bool onArmShape(const ShapeFrame& frame, const Eigen::Vector3f& position_m) const;
    size_t size() const { return size_t(descriptors_.rows); }
    size_t points() const { return points_; }  // distinct physical points
    const cv::Mat& descriptors() const { return descriptors_; }
    const ArmParams& params() const { return params_; }

private:
    void mergeCopies();
    cv::Mat descriptors_;
    std::vector<int64_t> groups_;  // point of each row, after merging copies
    std::vector<Eigen::Vector3f> positions_;
    std::vector<int> snapshotOf_;
    size_t points_ = 0;
    ArmParams params_;
    std::unique_ptr<cv::flann::Index> index_;
};

// The arm features of a training session's snapshots (Background-labelled features left out).
ArmFeatures armFeaturesFrom(const std::vector<Snapshot>& snapshots, const std::string& source);

}  // namespace heft
